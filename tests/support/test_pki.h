// A certificate authority and certificates made with openssl at run time, for the tests of
// TLS and mutual TLS: nothing secret is kept in the repository.
#pragma once

#include <cstdlib>
#include <fstream>
#include <string>

namespace save::testing {

struct TestPki {
  std::string dir;
  std::string ca_cert, server_cert, server_key, client_cert, client_key;
  std::string tokens;   // a token file: alice and bob
  static constexpr const char* kAliceToken = "alice-token-0123456789abcdef";
  static constexpr const char* kBobToken = "bob-token-fedcba9876543210";
};

/* Writes a CA, a server certificate for 127.0.0.1 and localhost, a client certificate and
   a token file into `dir` (created). false when openssl fails. */
inline bool MakeTestPki(const std::string& dir, TestPki* pki) {
  pki->dir = dir;
  pki->ca_cert = dir + "/ca.pem";
  pki->server_cert = dir + "/server.pem";
  pki->server_key = dir + "/server.key";
  pki->client_cert = dir + "/client.pem";
  pki->client_key = dir + "/client.key";
  pki->tokens = dir + "/tokens.yaml";
  const std::string q = " 2>>" + dir + "/openssl.log";
  const std::string commands =
      "mkdir -p " + dir + " && cd " + dir + " && " +
      "openssl req -x509 -newkey rsa:2048 -nodes -days 2 -subj /CN=save-test-ca -keyout ca.key -out ca.pem" + q + " && " +
      "openssl req -newkey rsa:2048 -nodes -subj /CN=localhost -keyout server.key -out server.csr" + q + " && " +
      "openssl x509 -req -in server.csr -CA ca.pem -CAkey ca.key -CAcreateserial -days 2 -extfile server.ext "
      "-out server.pem" + q + " && " +
      "openssl req -newkey rsa:2048 -nodes -subj /CN=robot-1 -keyout client.key -out client.csr" + q + " && " +
      "openssl x509 -req -in client.csr -CA ca.pem -CAkey ca.key -CAcreateserial -days 2 -out client.pem" + q;
  if (std::system(("mkdir -p " + dir).c_str()) != 0) return false;
  std::ofstream(dir + "/server.ext") << "subjectAltName=IP:127.0.0.1,DNS:localhost\n";
  if (std::system(commands.c_str()) != 0) return false;
  std::ofstream(pki->tokens) << "tokens:\n  - principal: alice\n    token: " << TestPki::kAliceToken
                             << "\n  - principal: bob\n    token: " << TestPki::kBobToken << "\n";
  std::ofstream(dir + "/alice.token") << TestPki::kAliceToken << "\n";
  std::ofstream(dir + "/bob.token") << TestPki::kBobToken << "\n";
  return true;
}

}  // namespace save::testing
