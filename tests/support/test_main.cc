// The main() of every GoogleTest executable (save_test): the tests' files go to a scratch
// directory of this process's own, which ::testing::TempDir() returns (TEST_TMPDIR, which
// the servers a test starts inherit), and which is removed when every test passed. When
// one failed it is kept, and its path printed, for the logs of the servers in it; with
// SAVE_KEEP_TEST_FILES=1 it is always kept. When it cannot be made (a TEST_TMPDIR that
// does not exist) the tests run as before, writing where TempDir() pointed: a listing of
// the tests (gtest_discover_tests, at build time) must not fail for it.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  // Under the directory TempDir() names before this (TEST_TMPDIR, else TMPDIR, else /tmp).
  const std::string pattern = ::testing::TempDir() + "save_test_XXXXXX";
  std::vector<char> buffer(pattern.begin(), pattern.end());
  buffer.push_back('\0');
  const char* scratch = ::mkdtemp(buffer.data());
  if (scratch == nullptr) {
    const std::string what = "cannot create a scratch directory " + pattern + ", the tests write to " + ::testing::TempDir();
    std::perror(what.c_str());
    return RUN_ALL_TESTS();
  }
  ::setenv("TEST_TMPDIR", scratch, 1);
  const int result = RUN_ALL_TESTS();
  const char* keep = std::getenv("SAVE_KEEP_TEST_FILES");
  if (result == 0 && (keep == nullptr || std::string(keep) != "1")) {
    std::error_code ec;
    std::filesystem::remove_all(scratch, ec);
    if (ec) std::fprintf(stderr, "could not remove the test files in %s: %s\n", scratch, ec.message().c_str());
  } else {
    std::fprintf(stderr, "the test files are kept in %s\n", scratch);
  }
  return result;
}
