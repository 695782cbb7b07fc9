#include "sim/simulator.h"

#include <cmath>

#include "sim/robot/motion.h"
#include "sim/sensors/laser_scanner.h"

namespace save::sim {

struct Simulator::ActiveMotion {
  uint64_t id = 0;
  Motion motion;
  Pose2D goal;
  bool check_goal = true;
  double t_start = 0.0, t = 0.0;
  double capture_period = 0.0, pose_period = 0.0, next_capture = INFINITY, next_pose = INFINITY, limit = INFINITY;
  int pending_poses = 0, pending_captures = 0;   // events of the latest step not yet handed out
  bool over = false;                             // no further step; `report` is the end
  MotionReport report;
};


Simulator::Simulator() : rng_(1) {}
Simulator::~Simulator() = default;

bool Simulator::LoadWorld(WorldSpec world, std::string* error) {
  auto spec = std::make_unique<WorldSpec>(std::move(world));
  auto bullet = std::make_unique<BulletWorld>(*spec, spec->robot);
  const int64_t contact = bullet->FootprintContact(spec->spawn);
  if (contact >= 0) {
    const ObjectSpec* object = spec->FindObject(static_cast<uint32_t>(contact));
    *error = "the spawn pose of world '" + spec->name + "' is in collision with " +
             (object ? "'" + object->name + "'" : std::string("a wall"));
    return false;
  }
  // Everything the new world needs is built before anything of the old one is let go: if
  // a build throws (memory), the simulator keeps its old world whole.
  auto scene = std::make_unique<Scene>(*spec);
  auto camera = std::make_unique<DepthCamera>(spec->camera);
  if (active_) Abort(active_->id, "interrupted by LoadWorld");
  scene_ = std::move(scene);
  bullet_ = std::move(bullet);
  camera_ = std::move(camera);
  world_ = std::move(spec);
  Reset();
  return true;
}

void Simulator::Reset() {
  if (active_) Abort(active_->id, "interrupted by Reset");
  pose_ = world_->spawn;
  sim_time_s_ = 0.0;
  captures_ = 0;
  rng_.seed(seed_);
}

const CaptureData& Simulator::Capture(bool with_laser) {
  camera_->Render(*scene_, pose_, &rng_, &capture_.image);
  capture_.laser_ranges.clear();
  if (with_laser) capture_.laser_ranges = ScanLaser(world_->laser, *scene_, pose_);
  capture_.robot_pose = pose_;
  capture_.sim_time_s = sim_time_s_;
  capture_.sequence = ++captures_;
  return capture_;
}

std::string Simulator::Describe(int64_t contact) const {
  if (contact == 0) return "a wall";
  const ObjectSpec* object = world_->FindObject(static_cast<uint32_t>(contact));
  return object ? "'" + object->name + "' (id " + std::to_string(contact) + ")" : "id " + std::to_string(contact);
}

uint64_t Simulator::Begin(const Motion& motion, const PathOptions& options, const Pose2D& goal, bool check_goal) {
  if (active_) Abort(active_->id, "interrupted by a new motion");
  active_ = std::make_unique<ActiveMotion>();
  ActiveMotion& m = *active_;
  m.id = next_motion_id_++;
  m.motion = motion;
  m.goal = goal;
  m.check_goal = check_goal;
  m.t_start = sim_time_s_;
  m.capture_period = options.capture_rate_hz > 0 ? 1.0 / options.capture_rate_hz : 0.0;
  m.pose_period = options.pose_rate_hz > 0 ? 1.0 / options.pose_rate_hz : 0.0;
  m.next_capture = m.capture_period > 0 ? m.capture_period : INFINITY;
  m.next_pose = m.pose_period > 0 ? m.pose_period : INFINITY;
  m.limit = options.timeout_sim_s > 0 ? options.timeout_sim_s : INFINITY;
  return m.id;
}

void Simulator::StepOnce(ActiveMotion& m) {
  if (m.t >= m.motion.duration()) {
    m.over = true;
    if (m.check_goal) {
      const RobotModel& robot = world_->robot;
      const bool near = Distance(pose_, m.goal) <= robot.goal_tolerance_xy_m &&
                        std::abs(WrapAngle(pose_.yaw - m.goal.yaw)) <= robot.goal_tolerance_yaw_rad;
      m.report.end = near ? MotionEnd::kReached : MotionEnd::kAborted;
      if (!near) m.report.detail = "ended outside the goal tolerance";
    }
    return;
  }
  const double next_t = std::min(m.motion.duration(), m.t + kStepS);
  if (next_t > m.limit) {
    m.over = true;
    m.report.end = MotionEnd::kAborted;
    m.report.detail = "timed out after " + std::to_string(m.limit) + " s of sim time";
    return;
  }
  const Pose2D next_pose_value = m.motion.At(next_t);
  const int64_t contact = bullet_->FootprintContact(next_pose_value);
  if (contact >= 0) {
    m.over = true;
    m.report.end = MotionEnd::kCollision;
    m.report.detail = "stopped before hitting " + Describe(contact);
    return;
  }
  m.t = next_t;
  pose_ = next_pose_value;
  sim_time_s_ = m.t_start + m.t;
  // Events that fall inside this step are emitted at the step's end pose and time.
  while (m.next_pose <= m.t + 1e-9) {
    ++m.pending_poses;
    m.next_pose += m.pose_period;
  }
  while (m.next_capture <= m.t + 1e-9) {
    ++m.pending_captures;
    m.next_capture += m.capture_period;
  }
}

MotionReport Simulator::End(ActiveMotion& m) {
  MotionReport report = m.report;
  report.final_pose = pose_;
  report.travelled_m = m.motion.TravelledAt(m.t);
  report.sim_time_s = sim_time_s_;
  active_.reset();
  return report;
}

uint64_t Simulator::StartPath(const std::vector<Pose2D>& path, const PathOptions& options) {
  return Begin(Motion::FollowPath(pose_, path, world_->robot), options, path.back(), true);
}

Simulator::Step Simulator::Advance(uint64_t id) {
  Step step;
  if (!active_ || active_->id != id) {
    step.report = id == ended_id_ ? ended_report_ : MotionReport{MotionEnd::kAborted, pose_, 0.0, sim_time_s_, "no such motion"};
    if (id == ended_id_) ended_id_ = 0;
    return step;
  }
  ActiveMotion& m = *active_;
  while (true) {
    if (m.pending_poses > 0) {
      --m.pending_poses;
      step.kind = Step::Kind::kPose;
      step.event = {MotionEvent::Kind::kPose, pose_, sim_time_s_, nullptr};
      return step;
    }
    if (m.pending_captures > 0) {
      --m.pending_captures;
      step.kind = Step::Kind::kCapture;
      step.event = {MotionEvent::Kind::kCapture, pose_, sim_time_s_, &Capture(true)};
      return step;
    }
    if (m.over) {
      step.report = End(m);
      return step;
    }
    StepOnce(m);
  }
}

void Simulator::Abort(uint64_t id, const std::string& detail) {
  if (!active_ || active_->id != id) return;
  active_->report.end = MotionEnd::kAborted;
  active_->report.detail = detail;
  ended_report_ = End(*active_);
  ended_id_ = id;
}

MotionReport Simulator::ExecutePath(const std::vector<Pose2D>& path, const PathOptions& options,
                                    const MotionCallback& on_event) {
  const uint64_t id = StartPath(path, options);
  while (true) {
    Step step = Advance(id);
    if (step.kind == Step::Kind::kEnd) return step.report;
    if (!on_event(step.event)) {
      Abort(id, "cancelled");
      return Advance(id).report;
    }
  }
}

MotionReport Simulator::Drive(double v, double w, double duration_s) {
  const Motion motion = Motion::Drive(pose_, v, w, duration_s, world_->robot);
  PathOptions options;
  options.capture_rate_hz = 0;
  options.pose_rate_hz = 0;
  const double t_start = sim_time_s_;
  const uint64_t id = Begin(motion, options, motion.end(), false);
  MotionReport report = Advance(id).report;   // no events: straight to the end
  if (report.end == MotionEnd::kReached) {
    sim_time_s_ = t_start + duration_s;   // a command that ends early still lasts its duration
    report.sim_time_s = sim_time_s_;
  }
  return report;
}

}  // namespace save::sim
