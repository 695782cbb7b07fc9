// Telling addresses only this machine can reach from the others, for the servers' refusal
// to serve other hosts unprotected and the client's refusal to send a token in the clear.
#pragma once

#include <arpa/inet.h>

#include <string>

namespace save {

/* True for HOST:PORT (or unix:PATH) addresses only this machine can reach: a literal
   IPv4 address in 127.0.0.0/8, [::1], localhost, or a unix socket. A host name other
   than localhost is not taken on trust: "127.example.com" may resolve anywhere. */
inline bool IsLoopbackAddress(const std::string& address) {
  if (address.rfind("unix:", 0) == 0) return true;
  const size_t colon = address.rfind(':');
  std::string host = colon == std::string::npos ? address : address.substr(0, colon);
  if (host.size() >= 2 && host.front() == '[' && host.back() == ']') host = host.substr(1, host.size() - 2);
  if (host == "localhost") return true;
  in_addr v4;
  if (inet_pton(AF_INET, host.c_str(), &v4) == 1) return (ntohl(v4.s_addr) >> 24) == 127;
  in6_addr v6;
  return inet_pton(AF_INET6, host.c_str(), &v6) == 1 && IN6_IS_ADDR_LOOPBACK(&v6);
}

}  // namespace save
