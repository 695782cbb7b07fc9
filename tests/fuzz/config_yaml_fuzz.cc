// The servers' config files (both sections, as RunServerMain reads them) and the token file.
#include <string>

#include "common/rpc/auth.h"
#include "common/rpc/service_host.h"
#include "common/yaml_file.h"
#include "server/service/planner_config.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const save::YamlFile file = save::ParseYamlText(text, "fuzz.yaml");
    try {
      save::rpc::TokenTable::Parse(file);
    } catch (const save::YamlError&) {
    }
    if (file.root.IsNull()) return 0;
    save::CheckKeys(file, file.root, {"server", "planner", "simulator", "log_level"}, "top level");
    save::rpc::ServerOptions options;
    save::rpc::ReadServerOptions(file, &options);
    save::planner::PlannerConfig config;
    save::planner::ReadPlannerConfig(file, &config);
    save::ReadString(file, file.root, "log_level", "info");
  } catch (const save::YamlError&) {
  }
  return 0;
}
