// A strategy and a gain metric of our own, written the way a lab adds its own: the
// worked example of docs/architecture.md ("Add a strategy", "Add a gain metric"). The
// tests register them in a planner built outside the tree (custom_planner.cc) and run a
// whole episode with them through the real servers.
#pragma once

#include "server/nbv/info_gain.h"
#include "server/nbv/strategy.h"

namespace save::testing {

/* "wide-ave": AVE's circle, half a metre wider. */
planner::StrategyInfo WideAveStrategy();
/* "rays-in-box": the number of the query's rays that meet a voxel of the target's box. */
planner::GainMetricInfo RaysInBoxGain();

/* Both into the global registries; false with `error` when either is refused. */
bool RegisterExamplePlugins(std::string* error);

}  // namespace save::testing
