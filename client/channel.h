// Channels and health probes the `save` CLI uses to talk to the servers, with TLS and a
// bearer token when the servers require them (docs/security.md).
#pragma once

#include <chrono>
#include <functional>
#include <memory>
#include <string>

#include <grpcpp/grpcpp.h>

#include "common/flags.h"

namespace save::client {

/* How the client proves who it is and checks whom it talks to. Empty = plaintext, no token. */
struct ClientSecurity {
  std::string tls_ca_file;        // TLS on: trust servers whose certificate this CA signed
  std::string tls_cert_file;      // mutual TLS: the client's certificate ...
  std::string tls_key_file;       // ... and its key
  std::string tls_server_name;    // the name to check in the certificate, when not the address's host
  std::string token_file;         // a file whose first line is the bearer token
  std::string token;              // read from token_file by Load()

  bool tls() const { return !tls_ca_file.empty(); }
  /* Reads the token file (and checks the TLS files exist); false with `error`. */
  bool Load(std::string* error);
  /* false with `error` when the token would cross the network in the clear: a token, no
     TLS, and an address other hosts can reach. */
  bool SafeFor(const std::string& address, std::string* error) const;
};

/* --tls-ca, --tls-cert, --tls-key, --tls-server-name and --token-file; the token file
   defaults to $SAVE_TOKEN_FILE. */
void AddSecurityFlags(FlagParser* flags, ClientSecurity* security);

/* A channel to host:port with the servers' raised message limit and a reconnect backoff of
   at most a second (a restarted server is found again quickly); TLS and the token as
   `security` says. The token goes on every call as "authorization: Bearer TOKEN". */
std::shared_ptr<grpc::Channel> MakeChannel(const std::string& address, const ClientSecurity& security = {});

/* The answer of grpc.health.v1.Health/Check for one service name. */
struct HealthAnswer {
  bool reached = false;        // the server answered at all
  std::string status;          // "SERVING", "NOT_SERVING", "UNKNOWN", or the RPC error
};

HealthAnswer CheckHealth(grpc::Channel& channel, const std::string& service, std::chrono::milliseconds timeout);

/* How long a client keeps calling a server that went away (UNAVAILABLE: restarting,
   unreachable) before it gives up; 0 = it does not retry. */
struct RetryPolicy {
  double reconnect_s = 0.0;
};

/* Calls `call` with a fresh context whose deadline is `timeout` from now. While the answer
   is UNAVAILABLE and `policy` allows, waits (50 ms, doubling to 1 s) and calls again with
   wait_for_ready, so the call goes out as soon as the server is back. Only for calls that
   are safe to repeat (reads, and changes carrying their idempotency key). */
grpc::Status CallWithRetry(const RetryPolicy& policy, std::chrono::milliseconds timeout,
                           const std::function<grpc::Status(grpc::ClientContext*)>& call);

}  // namespace save::client
