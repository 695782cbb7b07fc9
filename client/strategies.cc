#include "client/strategies.h"

#include <unistd.h>

#include <filesystem>
#include <iostream>

#include "client/benchmark.h"
#include "client/commands.h"
#include "client/server_process.h"
#include "common/flags.h"
#include "common/rpc/status_name.h"

namespace save::client {

bool FetchListing(v1::Planner::Stub& planner, PlannerListing* listing, std::string* error, bool* unimplemented) {
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
  v1::ListStrategiesResponse response;
  const grpc::Status status = planner.ListStrategies(&context, v1::ListStrategiesRequest(), &response);
  if (unimplemented != nullptr) *unimplemented = status.error_code() == grpc::StatusCode::UNIMPLEMENTED;
  if (!status.ok()) {
    *error = "ListStrategies failed: " + std::string(rpc::StatusCodeName(status.error_code())) + ": " +
             status.error_message();
    return false;
  }
  PlannerListing l;
  for (const v1::StrategyInfo& s : response.strategies()) {
    l.strategies.push_back({s.name(), s.label(), s.description(), {s.parameters().begin(), s.parameters().end()}});
  }
  for (const v1::GainMetricInfo& g : response.gain_metrics()) l.gain_metrics.push_back({g.name(), g.description()});
  for (const v1::TunableInfo& t : response.tunables()) {
    l.tunables.push_back({t.field(), t.min(), t.max(), t.default_value(), t.meaning()});
  }
  *listing = std::move(l);
  return true;
}

bool LocalPlannerListing(const std::string& log_dir, PlannerListing* listing, std::string* error) {
  ServerProcess planner(ExecutableDir() + "/save-planner", {"--log-level", "warning"}, log_dir + "/planner-listing-" + std::to_string(getpid()) + ".log");
  if (!planner.Start(std::chrono::seconds(30), error)) {
    *error = "cannot start save-planner to ask for its strategies: " + *error;
    return false;
  }
  auto stub = v1::Planner::NewStub(MakeChannel(planner.address(), ClientSecurity()));
  const bool ok = FetchListing(*stub, listing, error);
  planner.Stop();
  if (ok) std::filesystem::remove(planner.log_path());
  return ok;
}

std::string UnknownStrategy(const PlannerListing& listing, const std::string& flag, const std::string& name) {
  if (listing.FindStrategy(name) != nullptr) return "";
  return flag + ": unknown strategy '" + name + "' (the planner knows: " + listing.StrategyNames() +
         "; see save strategies)";
}

void UseStrategyLabels(const PlannerListing& listing) {
  std::map<std::string, std::string> labels;
  for (const ListedStrategy& s : listing.strategies) labels[s.name] = s.label;
  SetStrategyLabels(std::move(labels));
}

int RunStrategies(int argc, const char* const* argv) {
  std::string planner;
  FlagParser flags("save strategies",
                   "Prints the strategies, gain metrics and NextBestView tunables a planner knows\n"
                   "(its ListStrategies answer): the names --strategy and NextBestView take, the\n"
                   "labels the benchmark shows, and each tunable's range and default.");
  flags.AddString("planner", &planner, "HOST:PORT", "a running planner (default: start the save-planner beside save)");
  ClientSecurity security;
  AddSecurityFlags(&flags, &security);
  flags.SetEpilog("Example: save strategies --planner 127.0.0.1:50051\n"
                  "Exit codes: 0 on success, 1 when the planner cannot be asked, 2 on a usage error.\n");
  if (const int code = flags.ParseOrExit(argc, argv, 2); code >= 0) return code;
  PlannerListing listing;
  std::string error;
  bool ok;
  if (planner.empty()) {
    ok = LocalPlannerListing(std::filesystem::temp_directory_path().string(), &listing, &error);
  } else {
    if (!security.Load(&error) || !security.SafeFor(planner, &error)) return flags.UsageError(error);
    auto stub = v1::Planner::NewStub(MakeChannel(planner, security));
    ok = FetchListing(*stub, &listing, &error);
  }
  if (!ok) {
    std::cerr << "save strategies: " << error << "\n";
    return 1;
  }
  std::cout << FormatListing(listing);
  return 0;
}

}  // namespace save::client
