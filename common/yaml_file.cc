#include "common/yaml_file.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <cstring>

namespace save {
namespace {

std::string Quote(const YAML::Node& node) {
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  if (node.IsMap()) return "a map";
  if (node.IsSequence()) return "a list";
  return "nothing";
}

/* node[key] of a map; yaml-cpp throws its own exception for a key of anything else, which
   no caller expects: it would escape as a crash instead of a message naming the line. */
YAML::Node Child(const YamlFile& file, const YAML::Node& node, const std::string& key) {
  if (!node.IsMap()) {
    throw YamlError(Where(file, node) + ": expected a map holding '" + key + "', got " + Quote(node));
  }
  return node[key];
}

}  // namespace

YamlFile ParseYamlText(const std::string& text, const std::string& path) {
  try {
    return YamlFile{path, YAML::Load(text)};
  } catch (const YAML::ParserException& e) {
    throw YamlError(path + ":" + std::to_string(e.mark.line + 1) + ": YAML syntax error: " + e.msg);
  } catch (const YAML::Exception& e) {
    throw YamlError(path + ": cannot be read as YAML: " + e.msg);
  }
}

YamlFile LoadYamlFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw YamlError(path + ": cannot open: " + std::strerror(errno));
  std::stringstream text;
  text << in.rdbuf();
  return ParseYamlText(text.str(), path);
}

std::string Where(const YamlFile& file, const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  if (mark.line < 0) return file.path;
  return file.path + ":" + std::to_string(mark.line + 1);
}

void RequireMap(const YamlFile& file, const YAML::Node& node, const std::string& context) {
  if (!node.IsMap()) throw YamlError(Where(file, node) + ": '" + context + "': expected a map, got " + Quote(node));
}

void CheckKeys(const YamlFile& file, const YAML::Node& node, const std::vector<std::string>& known,
               const std::string& context) {
  RequireMap(file, node, context);
  for (const auto& entry : node) {
    const std::string key = entry.first.Scalar();
    bool found = false;
    for (const std::string& k : known) found = found || k == key;
    if (!found) {
      std::string list;
      for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
      throw YamlError(Where(file, entry.first) + ": unknown key '" + key + "' in '" + context +
                      "' (known: " + list + ")");
    }
  }
}

double AsDouble(const YamlFile& file, const YAML::Node& value, const std::string& what) {
  if (value.IsScalar()) {
    const std::string& text = value.Scalar();
    char* end = nullptr;
    errno = 0;
    const double parsed = std::strtod(text.c_str(), &end);
    if (!text.empty() && errno == 0 && end == text.c_str() + text.size() && std::isfinite(parsed)) {
      return parsed;
    }
  }
  throw YamlError(Where(file, value) + ": '" + what + "': expected a finite number, got " + Quote(value));
}

YAML::Node Require(const YamlFile& file, const YAML::Node& node, const std::string& key) {
  const YAML::Node value = Child(file, node, key);
  if (!value) throw YamlError(Where(file, node) + ": missing required key '" + key + "'");
  return value;
}

double ReadDouble(const YamlFile& file, const YAML::Node& node, const std::string& key, double fallback) {
  const YAML::Node value = Child(file, node, key);
  return value ? AsDouble(file, value, key) : fallback;
}

int64_t ReadInt(const YamlFile& file, const YAML::Node& node, const std::string& key, int64_t fallback) {
  const YAML::Node value = Child(file, node, key);
  if (!value) return fallback;
  if (value.IsScalar()) {
    const std::string& text = value.Scalar();
    char* end = nullptr;
    errno = 0;
    const long long parsed = std::strtoll(text.c_str(), &end, 10);
    if (!text.empty() && errno == 0 && end == text.c_str() + text.size()) return parsed;
  }
  throw YamlError(Where(file, value) + ": '" + key + "': expected an integer, got " + Quote(value));
}

bool ReadBool(const YamlFile& file, const YAML::Node& node, const std::string& key, bool fallback) {
  const YAML::Node value = Child(file, node, key);
  if (!value) return fallback;
  if (value.IsScalar()) {
    const std::string& text = value.Scalar();
    if (text == "true") return true;
    if (text == "false") return false;
  }
  throw YamlError(Where(file, value) + ": '" + key + "': expected true or false, got " + Quote(value));
}

std::string ReadString(const YamlFile& file, const YAML::Node& node, const std::string& key,
                       const std::string& fallback) {
  const YAML::Node value = Child(file, node, key);
  if (!value) return fallback;
  if (!value.IsScalar()) {
    throw YamlError(Where(file, value) + ": '" + key + "': expected a string, got " + Quote(value));
  }
  return value.Scalar();
}

}  // namespace save
