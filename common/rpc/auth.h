// Bearer tokens: who a call comes from.
//
// A token file maps each token to a principal, the name a server knows a client by:
//
//   tokens:
//     - principal: robot-1          # 1-64 characters of [A-Za-z0-9_.@-]
//       token: 9f2c...e1            # 16-256 printable characters, no spaces; unique
//
// With a table loaded (auth on), every call but the health checks must carry the metadata
// "authorization: Bearer TOKEN" of one of its tokens, else it gets UNAUTHENTICATED; the
// planner then lets each principal see only the sessions it created. Without one (auth
// off) every call is the anonymous principal "". Tokens are compared in constant time;
// they are secrets, so the file should be readable by the server's user only, and only
// TLS keeps them from being read off the network.
//
// Thread-safe once loaded: Authenticate is const.
#pragma once

#include <map>
#include <string>

#include <grpcpp/grpcpp.h>

#include "common/yaml_file.h"

namespace save::rpc {

class TokenTable {
 public:
  /* No tokens: auth off. */
  TokenTable() = default;
  /* Reads a token file; throws YamlError naming the file, line and problem. */
  static TokenTable Load(const std::string& path);
  /* The same from a parsed file. */
  static TokenTable Parse(const YamlFile& file);

  bool enabled() const { return !principals_.empty(); }
  size_t size() const { return principals_.size(); }

  /* OK with the caller's principal ("" when auth is off), or UNAUTHENTICATED. */
  grpc::Status Authenticate(const grpc::ServerContextBase& context, std::string* principal) const;
  /* The principal of `token`, or nullptr. Constant time in the token's bytes. */
  const std::string* Find(const std::string& token) const;

 private:
  std::map<std::string, std::string> principals_;   // token -> principal
};

/* The metadata a client sends its token in, and the value's prefix. */
inline constexpr const char* kAuthorizationKey = "authorization";
inline constexpr const char* kBearerPrefix = "Bearer ";

}  // namespace save::rpc
