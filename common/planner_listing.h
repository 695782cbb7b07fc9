// PlannerListing: what a planner can do — its strategies, gain metrics and NextBestView
// tunables — as plain data, and the one text both `save-planner --list-strategies` and
// `save strategies` print (markdown tables, which docs/api.md embeds verbatim).
#pragma once

#include <string>
#include <vector>

namespace save {

struct ListedStrategy {
  std::string name, label, description;
  std::vector<std::string> parameters;   // ListedTunable::field
};

struct ListedGainMetric {
  std::string name, description;
};

struct ListedTunable {
  std::string field;
  double min = 0.0, max = 0.0, default_value = 0.0;
  std::string meaning;
};

struct PlannerListing {
  std::vector<ListedStrategy> strategies;       // the first is the default
  std::vector<ListedGainMetric> gain_metrics;   // the first is the default
  std::vector<ListedTunable> tunables;

  /* The strategy of that name, or null. */
  const ListedStrategy* FindStrategy(const std::string& name) const;
  /* "s-ave, ave, frontier". */
  std::string StrategyNames() const;
};

/* Three markdown tables: strategies, gain metrics, tunables (with which strategies read
   each). */
std::string FormatListing(const PlannerListing& listing);

}  // namespace save
