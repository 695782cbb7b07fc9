#include "common/rpc/auth.h"

#include <set>

#include "common/yaml_file.h"

namespace save::rpc {
namespace {

bool ValidPrincipal(const std::string& p) {
  if (p.empty() || p.size() > 64) return false;
  for (const char c : p) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' ||
                    c == '.' || c == '@';
    if (!ok) return false;
  }
  return true;
}

bool ValidToken(const std::string& t) {
  if (t.size() < 16 || t.size() > 256) return false;
  for (const char c : t) {
    if (c <= ' ' || c > '~') return false;
  }
  return true;
}

/* Compares without an early exit, so the time taken does not tell how much matched. */
bool SameBytes(const std::string& a, const std::string& b) {
  unsigned char diff = a.size() == b.size() ? 0 : 1;
  const size_t n = std::min(a.size(), b.size());
  for (size_t i = 0; i < n; ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i]);
  return diff == 0;
}

}  // namespace

TokenTable TokenTable::Load(const std::string& path) { return Parse(LoadYamlFile(path)); }

TokenTable TokenTable::Parse(const YamlFile& file) {
  RequireMap(file, file.root, "top level");
  CheckKeys(file, file.root, {"tokens"}, "top level");
  const YAML::Node list = Require(file, file.root, "tokens");
  if (!list.IsSequence() || list.size() == 0) {
    throw YamlError(Where(file, list) + ": 'tokens': expected a non-empty list of {principal, token}");
  }
  TokenTable table;
  for (const YAML::Node& entry : list) {
    RequireMap(file, entry, "tokens[]");
    CheckKeys(file, entry, {"principal", "token"}, "tokens[]");
    Require(file, entry, "principal");
    Require(file, entry, "token");
    const std::string principal = ReadString(file, entry, "principal", "");
    const std::string token = ReadString(file, entry, "token", "");
    if (!ValidPrincipal(principal)) {
      throw YamlError(Where(file, entry["principal"]) + ": 'principal': 1-64 characters of [A-Za-z0-9_.@-]");
    }
    if (!ValidToken(token)) {
      throw YamlError(Where(file, entry["token"]) + ": 'token': 16-256 printable characters without spaces");
    }
    if (!table.principals_.emplace(token, principal).second) {
      throw YamlError(Where(file, entry["token"]) + ": 'token': the same token is listed twice");
    }
  }
  return table;
}

const std::string* TokenTable::Find(const std::string& token) const {
  const std::string* found = nullptr;
  for (const auto& [known, principal] : principals_) {   // every entry, match or not
    if (SameBytes(known, token)) found = &principal;
  }
  return found;
}

grpc::Status TokenTable::Authenticate(const grpc::ServerContextBase& context, std::string* principal) const {
  principal->clear();
  if (!enabled()) return grpc::Status::OK;
  const auto& metadata = context.client_metadata();
  const auto it = metadata.find(kAuthorizationKey);
  const std::string prefix = kBearerPrefix;
  if (it == metadata.end()) {
    return grpc::Status(grpc::StatusCode::UNAUTHENTICATED,
                        "this server needs a token: send metadata 'authorization: Bearer TOKEN'");
  }
  const std::string value(it->second.data(), it->second.size());
  const std::string* found = value.rfind(prefix, 0) == 0 ? Find(value.substr(prefix.size())) : nullptr;
  if (found == nullptr) return grpc::Status(grpc::StatusCode::UNAUTHENTICATED, "the bearer token is not valid here");
  *principal = *found;
  return grpc::Status::OK;
}

}  // namespace save::rpc
