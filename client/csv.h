// One CSV field as RFC 4180 has it: quoted (inner quotes doubled) only when it holds a
// comma, a quote or a line break. For the files `save` writes.
#pragma once

#include <string>

namespace save::client {

inline std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (const char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

}  // namespace save::client
