#include "server/nbv/nbv_parameters.h"

namespace save::planner {
namespace {

/* A row with the accessor that reads it from its struct. */
template <class T>
struct Row {
  ParameterInfo info;
  double (*get)(const T&);
};

template <class T>
ParameterInfo WithDefault(ParameterInfo info, double (*get)(const T&)) {   // the row with T{}'s value
  info.default_value = get(T{});
  return info;
}

// The rows, struct by struct. A range is checked on the value in force (a request's 0
// means "the default" and is replaced first).
const std::vector<Row<NbvParameters>>& ParameterRows() {
  using P = NbvParameters;
  static const std::vector<Row<P>> rows = {
      {{"parameters.num_candidates", 3, 256, 0, "candidate views around the target"},
       [](const P& p) { return double(p.num_candidates); }},
      {{"parameters.sphere_rings", 1, 16, 0, "pitch rings of the sphere layout"},
       [](const P& p) { return double(p.sphere_rings); }},
      {{"parameters.sphere_max_pitch_rad", 0, 1.5, 0, "the sphere layout's steepest pitch"},
       [](const P& p) { return p.sphere_max_pitch_rad; }},
      {{"parameters.offset_m", 0, 5, 0, "AVE's offset added to the object's half-extent"},
       [](const P& p) { return p.ave.offset_m; }},
      {{"parameters.clearance_m", 0, 10, 0, "AVE's clearance between the object and the robot"},
       [](const P& p) { return p.ave.clearance_m; }},
      {{"parameters.dmax_m", 0, 20, 0, "S-AvE's longest viewing distance Dmax"}, [](const P& p) { return p.dmax_m; }},
      {{"parameters.gain_rays_h", 1, 4096, 0, "gain rays across"}, [](const P& p) { return double(p.gain_rays_h); }},
      {{"parameters.gain_rays_v", 1, 4096, 0, "gain rays down"}, [](const P& p) { return double(p.gain_rays_v); }},
      {{"parameters.gain_threshold", 0, 1e12, 0, "below this best gain an object counts as reconstructed"},
       [](const P& p) { return p.gain_threshold; }},
      {{"parameters.views_per_object", 1, 1000, 0, "reached views before an object is processed"},
       [](const P& p) { return double(p.views_per_object); }},
      {{"parameters.box_inflation_m", 0, 2, 0, "the target box's growth for the gain"},
       [](const P& p) { return p.box_inflation_m; }},
      {{"parameters.coverage_share", 1e-6, 1, 0, "share of the predicted visible surface below which a view adds too little"},
       [](const P& p) { return p.coverage_share; }},
  };
  return rows;
}

const std::vector<Row<FrontierParams>>& FrontierRows() {
  using F = FrontierParams;
  static const std::vector<Row<F>> rows = {
      {{"frontier.min_cluster_cells", 1, 100000, 0, "smallest frontier cluster, in grid cells"},
       [](const F& f) { return double(f.min_cluster_cells); }},
      {{"frontier.min_distance_m", 0, 10, 0, "frontiers closer than this are skipped"},
       [](const F& f) { return f.min_distance_m; }},
      {{"frontier.weight_distance", 0, 10, 0, "score weight of the frontier's distance"},
       [](const F& f) { return f.weight_distance; }},
      {{"frontier.weight_heading", 0, 10, 0, "score weight of the turn towards it"},
       [](const F& f) { return f.weight_heading; }},
      {{"frontier.weight_clearance", 0, 10, 0, "score weight of the goal's clearance"},
       [](const F& f) { return f.weight_clearance; }},
      {{"frontier.look_around_turns", 0, 16, 0, "turns in place at a reached frontier"},
       [](const F& f) { return double(f.look_around_turns); }},
      {{"frontier.look_around_turn_rad", 0, 3.14159, 0, "the angle of each turn"},
       [](const F& f) { return f.look_around_turn_rad; }},
      {{"frontier.max_reached", 1, 100, 0, "times a frontier may be reached before it is dropped"},
       [](const F& f) { return double(f.max_reached); }},
  };
  return rows;
}

const std::vector<Row<Budget>>& BudgetRows() {
  using B = Budget;
  static const std::vector<Row<B>> rows = {
      {{"budget.max_sim_time_s", 0, 1e9, 0, "DONE once the episode's sim time reaches it (0 = none)"},
       [](const B& b) { return b.max_sim_time_s; }},
      {{"budget.max_views", 0, 4294967295.0, 0, "DONE once this many views were reached (0 = none)"},
       [](const B& b) { return double(b.max_views); }},
      {{"budget.max_path_length_m", 0, 1e9, 0, "DONE once the robot drove this far (0 = none)"},
       [](const B& b) { return b.max_path_length_m; }},
  };
  return rows;
}

template <class T>
bool CheckRows(const std::vector<Row<T>>& rows, const T& value, FieldError* error) {
  for (const Row<T>& row : rows) {
    if (!CheckRange(row.info.field, row.get(value), row.info.min, row.info.max, error)) return false;
  }
  return true;
}

template <class T>
void Append(const std::vector<Row<T>>& rows, std::vector<ParameterInfo>* out) {
  for (const Row<T>& row : rows) out->push_back(WithDefault(row.info, row.get));
}

}  // namespace

double NbvParameters::RaysPerObject() const {
  return double(num_candidates) * (sphere ? sphere_rings : 1) * gain_rays_h * gain_rays_v;
}

bool NbvParameters::IsValid(FieldError* error) const {
  if (!CheckRows(ParameterRows(), *this, error)) return false;
  if (RaysPerObject() > kMaxRaysPerObject) {
    *error = {"parameters",
              "num_candidates x sphere_rings x gain_rays_h x gain_rays_v = " + std::to_string(int64_t(RaysPerObject())) +
                  " rays per object exceed the limit of 50,000,000",
              FieldError::Kind::kTooMuchWork};
    return false;
  }
  return true;
}

bool Budget::IsValid(FieldError* error) const { return CheckRows(BudgetRows(), *this, error); }

bool IsValidFrontier(const FrontierParams& frontier, FieldError* error) {
  return CheckRows(FrontierRows(), frontier, error);
}

const std::vector<ParameterInfo>& DecisionParameters() {
  static const std::vector<ParameterInfo> table = [] {
    std::vector<ParameterInfo> t;
    Append(ParameterRows(), &t);
    Append(FrontierRows(), &t);
    Append(BudgetRows(), &t);
    return t;
  }();
  return table;
}

const ParameterInfo* FindParameter(const std::string& field) {
  for (const ParameterInfo& p : DecisionParameters()) {
    if (p.field == field) return &p;
  }
  return nullptr;
}

}  // namespace save::planner
