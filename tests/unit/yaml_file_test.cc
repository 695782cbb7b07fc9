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
  const YamlFile file = ParseYamlText(
      "server:\n  listen: 0.0.0.0:7000\n  workers: 3\n  max_queued_calls: 9\n  shutdown_grace_s: 1.5\n"
      "  stream_idle_timeout_s: 2.5\n  tls_cert: c.pem\n  tls_key: k.pem\n  tls_client_ca: ca.pem\n"
      "  tokens: t.yaml\n  allow_insecure: true\n  health_listen: 0.0.0.0:7001\n",
      "cfg.yaml");
  rpc::ServerOptions options;
  rpc::ReadServerOptions(file, &options);
  EXPECT_EQ(options.listen, "0.0.0.0:7000");
  EXPECT_EQ(options.workers, 3);
  EXPECT_EQ(options.max_queued_calls, 9);
  EXPECT_EQ(options.stream_idle_timeout_s, 2.5);
  EXPECT_EQ(options.tls_cert_file, "c.pem");
  EXPECT_EQ(options.tls_key_file, "k.pem");
  EXPECT_EQ(options.tls_client_ca_file, "ca.pem");
  EXPECT_EQ(options.tokens_file, "t.yaml");
  EXPECT_TRUE(options.allow_insecure);
  EXPECT_EQ(options.health_listen, "0.0.0.0:7001");
  EXPECT_EQ(options.shutdown_grace_s, 1.5);
  EXPECT_EQ(options.max_message_bytes, 64 << 20);  // untouched default
}

TEST(YamlFileTest, ErrorsNameFileLineAndKey) {
  EXPECT_EQ(ErrorOf("server:\n  listen: a:1\n  workers: many\n"),
            "cfg.yaml:3: 'workers': expected an integer, got 'many'");
  EXPECT_EQ(ErrorOf("server:\n  lisen: a:1\n"),
            "cfg.yaml:2: unknown key 'lisen' in 'server' (known: listen, workers, max_queued_calls, "
            "stream_idle_timeout_s, max_message_mib, shutdown_grace_s, compute_threads, tls_cert, tls_key, "
            "tls_client_ca, tokens, allow_insecure, health_listen)");
  EXPECT_EQ(ErrorOf("server:\n  shutdown_grace_s: .nan\n"),
            "cfg.yaml:2: 'shutdown_grace_s': expected a finite number, got '.nan'");
  EXPECT_EQ(ErrorOf("server:\n  workers: 0\n"), "cfg.yaml:2: 'workers': must be in [1, 256]");
  // The old key says what replaced it.
  EXPECT_NE(ErrorOf("server:\n  max_threads: 16\n").find("set 'workers'"), std::string::npos);
  EXPECT_EQ(ErrorOf("server: [1, 2]\n"), "cfg.yaml:1: 'server': expected a map, got a list");
  // Found by the config fuzzer: a section that is a scalar made yaml-cpp throw its own
  // exception past every handler, and the server died with "terminate called".
  EXPECT_EQ(ErrorOf("server:\n 0052\n"), "cfg.yaml:2: 'server': expected a map, got '0052'");
  const YamlFile scalar = ParseYamlText("just text", "cfg.yaml");
  EXPECT_THROW(ReadInt(scalar, scalar.root, "workers", 1), YamlError);
  EXPECT_THROW(Require(scalar, scalar.root, "workers"), YamlError);
  EXPECT_NE(ErrorOf("server: {listen: [\n").find("cfg.yaml:"), std::string::npos);
}

TEST(YamlFileTest, MissingFileIsAnError) {
  EXPECT_THROW(LoadYamlFile("/nonexistent/cfg.yaml"), YamlError);
}

}  // namespace
}  // namespace save
