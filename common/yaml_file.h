// Reading the project's YAML files (server configs, worlds) with errors that name the
// file, the line and the key, e.g. "worlds/x.yaml:12: 'yaw': expected a number, got 'abc'".
//
// Every reader throws YamlError on malformed input; callers turn it into an exit code or
// a gRPC status. Lines are 1-based.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace save {

class YamlError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/* A parsed file together with its path, for messages. */
struct YamlFile {
  std::string path;
  YAML::Node root;
};

/* Reads and parses `path`; throws YamlError when it cannot be read or parsed. */
YamlFile LoadYamlFile(const std::string& path);
/* Parses text; `path` is only used in messages. */
YamlFile ParseYamlText(const std::string& text, const std::string& path);

/* "path:line" of a node. */
std::string Where(const YamlFile& file, const YAML::Node& node);

/* Throws unless `node` is a map whose keys are all in `known`. */
void RequireMap(const YamlFile& file, const YAML::Node& node, const std::string& context);
void CheckKeys(const YamlFile& file, const YAML::Node& node, const std::vector<std::string>& known,
               const std::string& context);

/* Typed readers: the value of `key` in map `node`, `fallback` when the key is absent,
   YamlError when it is present but of the wrong type. Numbers must be finite. */
double ReadDouble(const YamlFile& file, const YAML::Node& node, const std::string& key, double fallback);
int64_t ReadInt(const YamlFile& file, const YAML::Node& node, const std::string& key, int64_t fallback);
bool ReadBool(const YamlFile& file, const YAML::Node& node, const std::string& key, bool fallback);
std::string ReadString(const YamlFile& file, const YAML::Node& node, const std::string& key,
                       const std::string& fallback);
/* The value of a required key; throws naming the key when it is missing. */
YAML::Node Require(const YamlFile& file, const YAML::Node& node, const std::string& key);
/* A scalar node as a finite double; `what` names it in the message. */
double AsDouble(const YamlFile& file, const YAML::Node& value, const std::string& what);

}  // namespace save
