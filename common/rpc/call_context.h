// CallContext: what the services of one server share — where their calls' work runs, the
// idle limit of their streams, and who their callers are — and Unary(), the start of
// every unary handler: authenticate on gRPC's thread, then do the work on the pool.
#pragma once

#include <chrono>
#include <functional>
#include <string>

#include <grpcpp/grpcpp.h>

#include "common/rpc/auth.h"
#include "common/rpc/call_pool.h"
#include "common/rpc/watchdog.h"

namespace save::rpc {

/* Owned by the ServiceHost, valid while it lives. */
struct CallContext {
  CallPool* pool = nullptr;
  Watchdog* watchdog = nullptr;
  std::chrono::milliseconds stream_idle{30000};
  const TokenTable* tokens = nullptr;

  /* OK with the caller's principal, or UNAUTHENTICATED. */
  grpc::Status Authenticate(const grpc::ServerContextBase& context, std::string* principal) const {
    static const TokenTable kNone;
    return (tokens ? *tokens : kNone).Authenticate(context, principal);
  }
};

/* A unary call: UNAUTHENTICATED at once without a valid token, else `work` (given the
   caller's principal) on the pool, and the call finished with its status. */
inline grpc::ServerUnaryReactor* Unary(const CallContext& calls, grpc::CallbackServerContext* context,
                                       std::function<grpc::Status(const std::string& principal)> work) {
  std::string principal;
  const grpc::Status auth = calls.Authenticate(*context, &principal);
  if (!auth.ok()) {
    grpc::ServerUnaryReactor* reactor = context->DefaultReactor();
    reactor->Finish(auth);
    return reactor;
  }
  return RunUnary(calls.pool, context, [work = std::move(work), principal] { return work(principal); });
}

}  // namespace save::rpc
