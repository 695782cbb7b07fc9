// The subcommands of the `save` CLI. Each takes the whole argv (its flags start at
// argv[2]) and returns the process exit code: 0 success, 1 failure, 2 usage error.
#pragma once

namespace save::client {

inline constexpr const char* kDefaultPlannerAddress = "127.0.0.1:50051";
inline constexpr const char* kDefaultSimAddress = "127.0.0.1:50052";

int RunHealth(int argc, const char* const* argv);
int RunExplore(int argc, const char* const* argv);
int RunNbv(int argc, const char* const* argv);
int RunOracle(int argc, const char* const* argv);
int RunBenchmark(int argc, const char* const* argv);
int RunTeleop(int argc, const char* const* argv);
int RunLoad(int argc, const char* const* argv);
int RunStrategies(int argc, const char* const* argv);
int RunWorld(int argc, const char* const* argv);

}  // namespace save::client
