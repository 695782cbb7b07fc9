// Runs the `save` CLI as a child process and collects what it prints (stdout and stderr).
#pragma once

#include <sys/wait.h>

#include <cstdio>
#include <string>
#include <vector>

namespace save::testing {

/* The exit code of `SAVE_CLI_BIN args...` (128 + signal when it was killed); `output`
   gets both streams. */
inline int RunSave(const std::vector<std::string>& args, std::string* output) {
  std::string command = SAVE_CLI_BIN;
  for (const auto& a : args) command += " '" + a + "'";
  command += " 2>&1 </dev/null";   // no terminal: what CI sees, whoever runs the test
  FILE* pipe = ::popen(command.c_str(), "r");
  char buffer[512];
  output->clear();
  while (std::fgets(buffer, sizeof(buffer), pipe)) *output += buffer;
  const int status = ::pclose(pipe);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);   // a crash is no exit 0
}

}  // namespace save::testing
