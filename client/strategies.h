// What the planner can do, as the CLI learns it: the ListStrategies RPC, `save strategies`,
// and the check of a strategy name against the planner that will run it.
#pragma once

#include <string>

#include "client/channel.h"
#include "common/planner_listing.h"
#include "save/v1/planner.grpc.pb.h"

namespace save::client {

/* The planner's listing; false with `error` when the call fails, and `unimplemented`
   (may be null) set when the planner predates ListStrategies. */
bool FetchListing(v1::Planner::Stub& planner, PlannerListing* listing, std::string* error, bool* unimplemented = nullptr);

/* The listing of the save-planner beside this executable, started for the question on a
   free loopback port (its log in `log_dir`) and stopped again. */
bool LocalPlannerListing(const std::string& log_dir, PlannerListing* listing, std::string* error);

/* "" when `listing` has the strategy `name`; else the usage error, for `flag`. */
std::string UnknownStrategy(const PlannerListing& listing, const std::string& flag, const std::string& name);

/* Makes StrategyLabel (benchmark.h) show the planner's labels. */
void UseStrategyLabels(const PlannerListing& listing);

}  // namespace save::client
