// One exploration episode against a planner and a simulator: load the world, look around,
// then capture -> IntegrateScan -> NextBestView -> ExecutePath (integrating the captures
// streamed on the way) -> ReportOutcome until the planner answers DONE, the sim-time
// budget runs out or `max_steps` decisions were made. After every step the metrics are
// measured against the simulator's ground truth (client/metrics).
//
//   EpisodeOptions options{.world = "unit_room", .strategy = "s-ave"};
//   EpisodeResult result;
//   if (!RunEpisode(*planner_stub, *sim_stub, options, nullptr, &result, &error)) ...
//   WriteEpisodeFiles(result, "out/", &error);
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "client/episode_map.h"
#include "client/metrics.h"
#include "client/channel.h"
#include "save/v1/planner.grpc.pb.h"
#include "save/v1/simulator.grpc.pb.h"

namespace save::client {

/* One object's voxels from the visibility oracle (client/oracle.h). */
struct VisibleVoxels {
  uint32_t instance_id = 0;
  uint64_t truth_voxels = 0;        // the oracle's truth count: must equal the simulator's
  std::vector<VoxelKey> keys;       // visible from some reachable pose
};

struct EpisodeOptions {
  std::string world;
  std::string strategy = "s-ave";
  std::string session_id = "explore";
  double resolution_m = 0.05;
  double budget_sim_s = 0.0;   // 0 = no limit
  uint64_t seed = 0;           // the simulator's depth-noise seed; 0 = its default
  double capture_rate_hz = 1.0;   // captures per sim second while a path is driven
  double depth_noise_m = 0.0;     // > 0: the camera's depth-noise standard deviation; 0 = the world's
  uint32_t camera_width_px = 0;   // > 0: the camera renders this wide (height by the aspect, FOV kept); 0 = the world's
  int max_steps = 200;         // decisions at most (a guard against a planner that never ends)
  uint32_t views_per_object = 0;   // reached views before the planner processes an object; 0 = its default, 1
  // The oracle's answer for this world at this resolution; empty = none (ori_achievable
  // is then unknown). When its truth counts differ from the simulator's ground truth the
  // oracle is ignored and EpisodeResult::oracle_note says why.
  std::vector<VisibleVoxels> visible;
  // Every surface voxel of the world (floor, walls, objects), with the oracle: the truth
  // of the map's precision (EpisodeResult::precision); empty = precision unknown.
  std::vector<VoxelKey> surfaces;
  // The planner session's occupancy model (client/map_profiles.h); unset fields take the
  // planner's defaults (OctoMap's).
  v1::SensorModel sensor_model;
  // Shadow maps: each capture is also integrated into a session of its own per entry
  // (name, occupancy model), which plans nothing; the episode's end scores each the same
  // way (EpisodeResult::shadows). The same trajectory, mapped several ways.
  std::vector<std::pair<std::string, v1::SensorModel>> shadow_maps;
  // Polled between steps and while a path is driven; true ends the episode INTERRUPTED.
  std::function<bool()> stop_requested;
  // How long calls to a planner that went away (restarting) are retried. Every change the
  // episode sends carries its idempotency key (scan ids, request ids, the decision id),
  // so a retry never applies twice; with a planner that keeps its data dir the episode
  // goes on where it was.
  RetryPolicy planner_retry;
};

/* The state after one step: a row of timeline.csv. */
struct TimelineRow {
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;
  double ori = 0.0;
  double oni = 0.0;
  double ori_achievable = -1.0;   // < 0: no oracle
  uint32_t objects_detected = 0;
  uint32_t objects_processed = 0;   // the planner is done with them (shown live, not in the CSV)
  uint32_t views_reached = 0;
  double path_length_m = 0.0;
};

/* One NextBestView decision and what became of it: a row of decisions.csv. */
struct DecisionRow {
  double sim_time_s = 0.0;         // when it was asked
  std::string goal_kind;           // GOAL_KIND_...
  uint32_t target_instance_id = 0;
  std::string target_class;
  double goal_x = 0, goal_y = 0, goal_yaw = 0;
  double best_gain = 0.0;
  uint32_t candidates = 0;
  bool ontology_used = false;
  double radius_m = 0, distance_m = 0, centre_x = 0, centre_y = 0;
  double observed_x = 0, observed_y = 0, observed_z = 0;   // the observed box's size
  std::string outcome;             // MOTION_OUTCOME_...
  std::string outcome_detail;      // the simulator's words, e.g. what the robot stopped short of
  double final_x = 0, final_y = 0, final_yaw = 0;   // where the motion ended
  double travelled_m = 0.0;
  double ori_after = 0.0;
  double gain_ms = 0.0, reachability_ms = 0.0, total_ms = 0.0;   // the planner's own timings of the call
};

struct EpisodeResult {
  std::string world, strategy;
  uint32_t objects_total = 0;
  std::vector<TimelineRow> timeline;   // the look-around, then one row per step
  uint32_t views_failed = 0;
  std::string end_reason;              // DONE_REASON_..., MAX_STEPS, INTERRUPTED or ERROR
  std::string end_detail;
  std::string map_ot;                  // the final map, MAP_FORMAT_OT bytes
  std::vector<DecisionRow> decisions;  // every decision that got a goal
  std::vector<ObjectScore> objects;    // per object at the last step
  std::vector<std::string> names, classes;   // of each of `objects`, from the ground truth
  std::vector<std::string> processed;  // the planner's processed_reason of each (empty: unprocessed or unseen)
  std::string oracle_note;             // why ori_achievable is unknown, when it is
  // The final map's precision: the share of its occupied voxels within one voxel
  // (Chebyshev) of a true surface, walls and floor included; < 0 when unknown (no oracle).
  double precision = -1.0;
  uint64_t occupied_voxels = 0;        // the final map's, of which `near_surface` are near a surface
  uint64_t near_surface = 0;
  struct ShadowScore {
    std::string name;
    double ori = 0.0, ori_achievable = -1.0, precision = -1.0;
  };
  std::vector<ShadowScore> shadows;    // per EpisodeOptions::shadow_maps entry, at the end
  // What map.png draws (client/episode_map.h); its occupied voxels are those within a voxel
  // of a true surface (all of them when precision is 1), none without the oracle.
  EpisodeMap map;
};

/* Runs the episode; false with `error` when an RPC fails (the servers' message), with
   `result` holding the steps so far and end_reason ERROR. The session
   `options.session_id` is deleted first if it exists. `progress` (may be null) is called
   after every step. */
bool RunEpisode(v1::Planner::Stub& planner, v1::Simulator::Stub& sim, const EpisodeOptions& options,
                const std::function<void(const TimelineRow&)>& progress, EpisodeResult* result, std::string* error);

/* The steps of an episode for loops other than RunEpisode's (save teleop drives by
   velocity commands): Start() loads the world, replaces the session, reads the ground
   truth and integrates a first capture; Measure() appends a timeline row; Finish()
   exports the final map into the result. Each returns false with `error` (and the result's
   end_reason ERROR) when an RPC fails. The stubs, options and outputs must outlive it. */
class Episode;
class EpisodeRunner {
 public:
  EpisodeRunner(v1::Planner::Stub& planner, v1::Simulator::Stub& sim, const EpisodeOptions& options, EpisodeResult* result,
                std::string* error);
  ~EpisodeRunner();
  bool Start();
  /* One capture at the current pose, integrated. */
  bool Capture();
  /* Drive(linear, angular) for duration_s of sim time; the distance counts in path_length_m. */
  bool Drive(double linear_mps, double angular_radps, double duration_s, v1::MotionResult* motion);
  bool Measure(const std::function<void(const TimelineRow&)>& progress);
  bool Finish();
  const v1::Pose2D& pose() const;

 private:
  std::unique_ptr<Episode> episode_;
};

/* Writes DIR/timeline.csv, DIR/summary.json, DIR/objects.csv (the last step per object),
   DIR/decisions.csv (the goals chosen) and DIR/map.ot (creating DIR). */
bool WriteEpisodeFiles(const EpisodeResult& result, const std::string& dir, std::string* error);

}  // namespace save::client
