#include "common/planner_listing.h"

#include <sstream>

#include "common/field_error.h"

namespace save {

const ListedStrategy* PlannerListing::FindStrategy(const std::string& name) const {
  for (const ListedStrategy& s : strategies) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

std::string PlannerListing::StrategyNames() const {
  std::string names;
  for (const ListedStrategy& s : strategies) names += (names.empty() ? "" : ", ") + s.name;
  return names;
}

std::string FormatListing(const PlannerListing& listing) {
  std::ostringstream out;
  out << "Strategies (NextBestViewRequest.strategy, save explore --strategy; the first is the default):\n\n"
      << "| name | label | what it does |\n|---|---|---|\n";
  for (const ListedStrategy& s : listing.strategies) {
    out << "| " << s.name << " | " << s.label << " | " << s.description << " |\n";
  }
  out << "\nGain metrics (NextBestViewRequest.gain_metric; the first is the default):\n\n"
      << "| name | what it scores |\n|---|---|\n";
  for (const ListedGainMetric& g : listing.gain_metrics) out << "| " << g.name << " | " << g.description << " |\n";
  out << "\nTunables (NextBestViewRequest fields; a request's 0 stands for the default; the value in force\n"
         "must lie in the range, whichever strategy reads it):\n\n"
      << "| field | range | default | read by | meaning |\n|---|---|---|---|---|\n";
  for (const ListedTunable& t : listing.tunables) {
    std::string readers;
    for (const ListedStrategy& s : listing.strategies) {
      for (const std::string& p : s.parameters) {
        if (p == t.field) readers += (readers.empty() ? "" : ", ") + s.name;
      }
    }
    out << "| " << t.field << " | [" << NumberText(t.min) << ", " << NumberText(t.max) << "] | "
        << NumberText(t.default_value) << " | " << (readers.empty() ? "-" : readers) << " | " << t.meaning << " |\n";
  }
  return out.str();
}

}  // namespace save
