// The `planner:` section of save-planner's config file (docs/configuration.md).
#pragma once

#include <string>

#include "common/yaml_file.h"
#include "server/service/planner_service.h"
#include "server/store/data_dir.h"

namespace save::planner {

struct PlannerConfig {
  PlannerLimits limits;
  std::string ontology;        // the typical-sizes file
  DataDir::Options data_dir;   // path empty = sessions in memory only
};

/* Reads the optional `planner:` map into `config`; keys not given keep their value.
   Throws YamlError naming the file, line and key. */
void ReadPlannerConfig(const YamlFile& file, PlannerConfig* config);

}  // namespace save::planner
