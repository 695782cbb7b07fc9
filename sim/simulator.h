// Simulator: the state of one simulation — the loaded world, the robot's pose and the sim
// clock — and what can be done with it: capture, follow a path, drive, ground truth.
//
// States: empty (no world; every call but LoadWorld fails with a kNoWorld error) ->
// loaded. LoadWorld replaces the world, Reset returns the robot to the spawn and the
// clock to 0. The clock only moves with the robot's motions (simulated time, not wall
// time).
//
// A path can also be followed step by step (StartPath, then Advance until kEnd): the
// service streams each event to its client without holding its lock in between, so other
// calls (a capture, a reset) run while a slow client reads. One motion runs at a time;
// Reset, LoadWorld and a new motion (StartPath, Drive) end a motion under way (ABORTED,
// saying by what), and its next Advance reports that end.
//
// Thread-safety: none; the service serialises all calls with one mutex (Bullet's world
// may only be used by one thread at a time here).
//
//   Simulator sim;
//   sim.LoadWorld(LoadWorldFile("worlds/prof_office.yaml"));
//   const CaptureData& capture = sim.Capture(true);
//   MotionReport report = sim.ExecutePath({{1.0, 0.0, 0.0}}, options, on_event);
#pragma once

#include <functional>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "common/pose2d.h"
#include "sim/sensors/depth_camera.h"
#include "sim/truth/ground_truth.h"
#include "sim/world/bullet_world.h"
#include "sim/world/ray_caster.h"
#include "sim/world/world_spec.h"

namespace save::sim {

struct CaptureData {
  DepthImage image;
  std::vector<float> laser_ranges;   // empty when the laser was skipped
  Pose2D robot_pose;
  double sim_time_s = 0.0;
  uint64_t sequence = 0;             // captures taken since the world was loaded
};

enum class MotionEnd { kReached, kCollision, kAborted };

struct MotionReport {
  MotionEnd end = MotionEnd::kReached;
  Pose2D final_pose;
  double travelled_m = 0.0;
  double sim_time_s = 0.0;
  std::string detail;
};

struct PathOptions {
  double capture_rate_hz = 1.0;    // 0 = no captures on the way
  double pose_rate_hz = 5.0;       // 0 = no pose events
  double timeout_sim_s = 0.0;      // 0 = none
};

/* What happens during a motion, in sim-time order. The callback returns false to stop
   (the client went away): the motion then ends ABORTED where the robot is. */
struct MotionEvent {
  enum class Kind { kPose, kCapture } kind;
  Pose2D pose;
  double sim_time_s = 0.0;
  const CaptureData* capture = nullptr;   // kCapture; valid during the callback only
};
using MotionCallback = std::function<bool(const MotionEvent&)>;

class Simulator {
 public:
  /* Collision checks along a motion happen every kStepS of sim time. */
  static constexpr double kStepS = 0.02;

  Simulator();
  ~Simulator();

  /* Builds the world with the given models (the world's own, possibly overridden) and
     places the robot at the spawn. Fails (returns false, `error` set) when the spawn
     pose is in collision; the previous world then stays loaded. */
  bool LoadWorld(WorldSpec world, std::string* error);
  bool loaded() const { return world_ != nullptr; }
  const WorldSpec& world() const { return *world_; }
  const RobotModel& robot() const { return world_->robot; }

  /* Seeds the depth noise; Reset() restarts the sequence. 0 means 1. */
  void set_seed(uint64_t seed) {
    seed_ = seed == 0 ? 1 : seed;
    rng_.seed(seed_);
  }
  void Reset();
  Pose2D pose() const { return pose_; }
  double sim_time_s() const { return sim_time_s_; }

  /* A capture at the current pose. The result lives in the simulator and is overwritten
     by the next capture (so repeated captures reuse its buffers). */
  const CaptureData& Capture(bool with_laser);
  /* Follows `path` to its end, calling `on_event` for each event (StartPath + Advance). */
  MotionReport ExecutePath(const std::vector<Pose2D>& path, const PathOptions& options, const MotionCallback& on_event);
  /* The clock always advances by duration_s unless the robot collides. */
  MotionReport Drive(double v, double w, double duration_s);

  /* Starts following `path` (at least one waypoint); returns the motion's id. A motion
     under way is ended first. */
  uint64_t StartPath(const std::vector<Pose2D>& path, const PathOptions& options);
  struct Step {
    enum class Kind { kPose, kCapture, kEnd } kind = Kind::kEnd;
    MotionEvent event{MotionEvent::Kind::kPose, {}, 0.0, nullptr};   // kPose, kCapture
    MotionReport report;                                           // kEnd
  };
  /* The next event of motion `id`, or its end. After kEnd the id is spent; asking again
     (or for an unknown id) answers kEnd ABORTED. */
  Step Advance(uint64_t id);
  /* Ends motion `id` where the robot is, ABORTED with `detail` (the client went away). */
  void Abort(uint64_t id, const std::string& detail);
  /* A motion is under way (started and not yet ended). */
  bool moving() const { return active_ != nullptr; }

  /* The id of what the robot touches at `pose` (-1 = free, 0 = a wall). */
  int64_t Contact(const Pose2D& pose) const { return bullet_->FootprintContact(pose); }
  const RayCaster& scene() const { return *scene_; }
  const DepthCamera& camera() const { return *camera_; }
  const BulletWorld& bullet() const { return *bullet_; }

 private:
  struct ActiveMotion;
  uint64_t Begin(const class Motion& motion, const PathOptions& options, const Pose2D& goal, bool check_goal);
  /* Moves one collision-check step, or ends the motion. */
  void StepOnce(ActiveMotion& m);
  /* The motion's report, and the motion is over. */
  MotionReport End(ActiveMotion& m);
  std::string Describe(int64_t contact) const;

  std::unique_ptr<WorldSpec> world_;
  std::unique_ptr<Scene> scene_;
  std::unique_ptr<BulletWorld> bullet_;
  std::unique_ptr<DepthCamera> camera_;
  std::mt19937_64 rng_;
  uint64_t seed_ = 1;
  Pose2D pose_;
  double sim_time_s_ = 0.0;
  uint64_t captures_ = 0;
  CaptureData capture_;   // the latest capture; its buffers are reused
  std::unique_ptr<ActiveMotion> active_;   // the motion under way, if any
  uint64_t next_motion_id_ = 1;
  uint64_t ended_id_ = 0;                  // the latest motion ended from outside (Reset, Abort, ...)
  MotionReport ended_report_;              // ... and its report, for its next Advance
};

}  // namespace save::sim
