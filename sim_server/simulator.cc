#include "sim_server/simulator.h"

#include <cmath>

#include "sim_server/robot/motion.h"
#include "sim_server/sensors/laser_scanner.h"

namespace save::sim {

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
  scene_ = std::make_unique<Scene>(*spec);
  bullet_ = std::move(bullet);
  camera_ = std::make_unique<DepthCamera>(spec->camera);
  world_ = std::move(spec);
  Reset();
  return true;
}

void Simulator::Reset() {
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

MotionReport Simulator::Run(const Motion& motion, const PathOptions& options, const MotionCallback& on_event,
                            const Pose2D& goal, bool check_goal) {
  const double t_start = sim_time_s_;
  const double capture_period = options.capture_rate_hz > 0 ? 1.0 / options.capture_rate_hz : 0.0;
  const double pose_period = options.pose_rate_hz > 0 ? 1.0 / options.pose_rate_hz : 0.0;
  double next_capture = capture_period > 0 ? capture_period : INFINITY;
  double next_pose = pose_period > 0 ? pose_period : INFINITY;
  const double limit = options.timeout_sim_s > 0 ? options.timeout_sim_s : INFINITY;
  MotionReport report;
  double t = 0.0;
  bool aborted = false;
  while (t < motion.duration()) {
    const double next_t = std::min(motion.duration(), t + kStepS);
    if (next_t > limit) {
      report.end = MotionEnd::kAborted;
      report.detail = "timed out after " + std::to_string(limit) + " s of sim time";
      aborted = true;
      break;
    }
    const Pose2D next_pose_value = motion.At(next_t);
    const int64_t contact = bullet_->FootprintContact(next_pose_value);
    if (contact >= 0) {
      report.end = MotionEnd::kCollision;
      report.detail = "stopped before hitting " + Describe(contact);
      aborted = true;
      break;
    }
    t = next_t;
    pose_ = next_pose_value;
    sim_time_s_ = t_start + t;
    // Events that fall inside this step are emitted at the step's end pose and time.
    bool keep_going = true;
    while (keep_going && next_pose <= t + 1e-9) {
      keep_going = on_event({MotionEvent::Kind::kPose, pose_, sim_time_s_, nullptr});
      next_pose += pose_period;
    }
    while (keep_going && next_capture <= t + 1e-9) {
      keep_going = on_event({MotionEvent::Kind::kCapture, pose_, sim_time_s_, &Capture(true)});
      next_capture += capture_period;
    }
    if (!keep_going) {
      report.end = MotionEnd::kAborted;
      report.detail = "cancelled";
      aborted = true;
      break;
    }
  }
  report.final_pose = pose_;
  report.travelled_m = motion.TravelledAt(t);
  report.sim_time_s = sim_time_s_;
  if (!aborted && check_goal) {
    const RobotModel& robot = world_->robot;
    const bool near = Distance(pose_, goal) <= robot.goal_tolerance_xy_m &&
                      std::abs(WrapAngle(pose_.yaw - goal.yaw)) <= robot.goal_tolerance_yaw_rad;
    report.end = near ? MotionEnd::kReached : MotionEnd::kAborted;
    if (!near) report.detail = "ended outside the goal tolerance";
  }
  return report;
}

MotionReport Simulator::ExecutePath(const std::vector<Pose2D>& path, const PathOptions& options,
                                    const MotionCallback& on_event) {
  const Motion motion = Motion::FollowPath(pose_, path, world_->robot);
  return Run(motion, options, on_event, path.back(), true);
}

MotionReport Simulator::Drive(double v, double w, double duration_s) {
  const Motion motion = Motion::Drive(pose_, v, w, duration_s, world_->robot);
  PathOptions options;
  options.capture_rate_hz = 0;
  options.pose_rate_hz = 0;
  const double t_start = sim_time_s_;
  MotionReport report = Run(motion, options, [](const MotionEvent&) { return true; }, motion.end(), false);
  if (report.end == MotionEnd::kReached) {
    sim_time_s_ = t_start + duration_s;   // a command that ends early still lasts its duration
    report.sim_time_s = sim_time_s_;
  }
  return report;
}

}  // namespace save::sim
