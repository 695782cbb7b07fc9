// save-sim: the simulation server. Serves save.v1.Simulator, health and reflection.
#include "common/rpc/server_main.h"
#include "sim/world/world_flags.h"
#include "sim_server/service/simulator_service.h"

int main(int argc, char** argv) {
  save::sim::SimulatorSettings settings;
  settings.worlds_dir = SAVE_DEFAULT_WORLDS_DIR;
  std::string worlds_flag;
  save::sim::WorldOptionFlags world_flags;
  save::rpc::ServerProgram program;
  program.name = "save-sim";
  program.summary =
      "The S-AvE simulation server: indoor worlds, a labelled RGB-D camera, a laser, a\n"
      "differential-drive robot and ground truth (gRPC service save.v1.Simulator, plus\n"
      "grpc.health.v1.Health and reflection).";
  program.default_listen = "127.0.0.1:50052";
  program.readiness = "save.v1.Simulator";
  program.config_sections = {"simulator"};
  program.add_flags = [&](save::FlagParser& flags) {
    flags.AddString("worlds", &worlds_flag, "DIR",
                    std::string("directory of world files, YAML or Gazebo .world/.sdf (default: ") + SAVE_DEFAULT_WORLDS_DIR + ")");
    world_flags.Add(&flags);
  };
  program.read_config = [&](const save::YamlFile& file) {
    if (const YAML::Node sim = file.root["simulator"]) {
      save::CheckKeys(file, sim, {"worlds_dir"}, "simulator");
      settings.worlds_dir = save::ReadString(file, sim, "worlds_dir", settings.worlds_dir);
    }
  };
  program.make_service = [&](const save::FlagParser&, const save::rpc::CallContext& calls,
                             std::unique_ptr<grpc::Service>* service, std::string* error) {
    if (!worlds_flag.empty()) settings.worlds_dir = worlds_flag;
    if (!world_flags.Parse(&settings.world_options, error)) return false;
    *service = std::make_unique<save::sim::SimulatorService>(settings, calls);
    return true;
  };
  return save::rpc::RunServerMain(program, argc, argv);
}
