#include "common/yaml_file.h"

#include <gtest/gtest.h>

#include "common/rpc/service_host.h"

namespace save {
namespace {

std::string ErrorOf(const std::string& text) {
  try {
    const YamlFile file = ParseYamlText(text, "cfg.yaml");
    rpc::ServerOptions options;
    rpc::ReadServerOptions(file, &options);
  } catch (const YamlError& e) {
    return e.what();
  }
  return "";
}

TEST(YamlFileTest, ReadsTheServerSection) {
  const YamlFile file = ParseYamlText("server:\n  listen: 0.0.0.0:7000\n  max_threads: 4\n  shutdown_grace_s: 1.5\n",
                                      "cfg.yaml");
  rpc::ServerOptions options;
  rpc::ReadServerOptions(file, &options);
  EXPECT_EQ(options.listen, "0.0.0.0:7000");
  EXPECT_EQ(options.max_threads, 4);
  EXPECT_EQ(options.shutdown_grace_s, 1.5);
  EXPECT_EQ(options.max_message_bytes, 64 << 20);  // untouched default
}

TEST(YamlFileTest, ErrorsNameFileLineAndKey) {
  EXPECT_EQ(ErrorOf("server:\n  listen: a:1\n  max_threads: many\n"),
            "cfg.yaml:3: 'max_threads': expected an integer, got 'many'");
  EXPECT_EQ(ErrorOf("server:\n  lisen: a:1\n"),
            "cfg.yaml:2: unknown key 'lisen' in 'server' (known: listen, max_threads, max_message_mib, shutdown_grace_s, compute_threads)");
  EXPECT_EQ(ErrorOf("server:\n  shutdown_grace_s: .nan\n"),
            "cfg.yaml:2: 'shutdown_grace_s': expected a finite number, got '.nan'");
  EXPECT_EQ(ErrorOf("server:\n  max_threads: 1\n"), "cfg.yaml:2: 'max_threads': must be in [2, 256]");
  EXPECT_EQ(ErrorOf("server: [1, 2]\n"), "cfg.yaml:1: 'server': expected a map, got a list");
  EXPECT_NE(ErrorOf("server: {listen: [\n").find("cfg.yaml:"), std::string::npos);
}

TEST(YamlFileTest, MissingFileIsAnError) {
  EXPECT_THROW(LoadYamlFile("/nonexistent/cfg.yaml"), YamlError);
}

}  // namespace
}  // namespace save
