// One CSV field as RFC 4180 has it: quoted (inner quotes doubled) only when it holds a
// comma, a quote or a line break. For the files `save` writes, and CsvSplit to read a
// line of them back.
#pragma once

#include <string>
#include <vector>

namespace save::client {

inline std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (const char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

/* The fields of one CSV line (without its line break), quotes undone as CsvField made them.
   A field holding a line break spans lines and cannot be read this way; an unterminated
   quote runs to the end of the line. */
inline std::vector<std::string> CsvSplit(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c != '"') {
        fields.back() += c;
      } else if (i + 1 < line.size() && line[i + 1] == '"') {
        fields.back() += '"';
        ++i;
      } else {
        quoted = false;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.emplace_back();
    } else {
      fields.back() += c;
    }
  }
  return fields;
}

}  // namespace save::client
