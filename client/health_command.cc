#include "client/commands.h"

#include <iomanip>
#include <iostream>

#include "client/channel.h"
#include "common/flags.h"

namespace save::client {

int RunHealth(int argc, const char* const* argv) {
  std::string planner = kDefaultPlannerAddress;
  std::string sim = kDefaultSimAddress;
  double timeout_s = 2.0;
  FlagParser flags("save health", "Asks both servers whether they are alive (health service \"\") and ready\n"
                                  "(their named service). Prints one line per server.");
  flags.AddString("planner", &planner, "HOST:PORT", "the planning server; empty to skip it");
  flags.AddString("sim", &sim, "HOST:PORT", "the simulation server; empty to skip it");
  flags.AddDouble("timeout-s", &timeout_s, "S", "how long to wait for each answer");
  ClientSecurity security;
  AddSecurityFlags(&flags, &security);
  flags.SetEpilog("Exit codes: 0 when every checked server is SERVING, 1 otherwise, 2 on a usage error.\n");
  if (const int code = flags.ParseOrExit(argc, argv, 2); code >= 0) return code;
  std::string security_error;
  if (!security.Load(&security_error)) return flags.UsageError(security_error);
  for (const std::string& address : {planner, sim}) {
    if (!address.empty() && !security.SafeFor(address, &security_error)) return flags.UsageError(security_error);
  }
  if (timeout_s <= 0 || timeout_s > 600) {
    std::cerr << "save health: --timeout-s must be in (0, 600]\n";
    return 2;
  }
  if (planner.empty() && sim.empty()) {
    std::cerr << "save health: nothing to check (both --planner and --sim are empty)\n";
    return 2;
  }
  const auto timeout = std::chrono::milliseconds(static_cast<int64_t>(timeout_s * 1000));
  bool all_serving = true;
  const auto check = [&](const char* label, const std::string& address, const std::string& service) {
    if (address.empty()) return;
    auto channel = MakeChannel(address, security);
    const HealthAnswer live = CheckHealth(*channel, "", timeout);
    const HealthAnswer ready = live.reached ? CheckHealth(*channel, service, timeout) : live;
    all_serving = all_serving && live.status == "SERVING" && ready.status == "SERVING";
    std::cout << std::left << std::setw(8) << label << std::setw(22) << address << "liveness " << std::setw(12)
              << live.status << " readiness(" << service << ") " << ready.status << "\n";
  };
  check("planner", planner, "save.v1.Planner");
  check("sim", sim, "save.v1.Simulator");
  return all_serving ? 0 : 1;
}

}  // namespace save::client
