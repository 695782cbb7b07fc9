// Channels and health probes the `save` CLI uses to talk to the servers.
#pragma once

#include <chrono>
#include <memory>
#include <string>

#include <grpcpp/grpcpp.h>

namespace save::client {

/* An insecure channel to host:port with the same raised message limit as the servers. */
std::shared_ptr<grpc::Channel> MakeChannel(const std::string& address);

/* The answer of grpc.health.v1.Health/Check for one service name. */
struct HealthAnswer {
  bool reached = false;        // the server answered at all
  std::string status;          // "SERVING", "NOT_SERVING", "UNKNOWN", or the RPC error
};

HealthAnswer CheckHealth(grpc::Channel& channel, const std::string& service, std::chrono::milliseconds timeout);

}  // namespace save::client
