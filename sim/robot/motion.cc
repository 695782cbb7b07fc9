#include "sim/robot/motion.h"

#include <algorithm>
#include <cmath>

namespace save::sim {
namespace {

constexpr double kSamePosition = 1e-3;   // metres: waypoints closer than this share a position
constexpr double kNoTurn = 1e-6;         // radians

}  // namespace

TrapezoidProfile::TrapezoidProfile(double distance, double max_speed, double max_accel)
    : distance_(std::max(0.0, distance)), speed_(max_speed), accel_(max_accel) {
  t_ramp_ = speed_ / accel_;
  if (accel_ * t_ramp_ * t_ramp_ >= distance_) {   // never reaches full speed: a triangle
    t_ramp_ = std::sqrt(distance_ / accel_);
    speed_ = accel_ * t_ramp_;
    duration_ = 2.0 * t_ramp_;
  } else {
    duration_ = 2.0 * t_ramp_ + (distance_ - accel_ * t_ramp_ * t_ramp_) / speed_;
  }
}

double TrapezoidProfile::Position(double t) const {
  t = std::clamp(t, 0.0, duration_);
  if (t < t_ramp_) return 0.5 * accel_ * t * t;
  const double cruise_end = duration_ - t_ramp_;
  const double d_ramp = 0.5 * accel_ * t_ramp_ * t_ramp_;
  if (t <= cruise_end) return d_ramp + speed_ * (t - t_ramp_);
  const double left = duration_ - t;
  return distance_ - 0.5 * accel_ * left * left;
}

void Motion::Add(Phase phase) {
  phase.t0 = duration_;
  phase.travelled0 = TravelledAt(duration_);
  duration_ += phase.profile.duration();
  end_ = PhaseAt(phase, phase.profile.duration());
  phases_.push_back(phase);
}

Motion Motion::FollowPath(const Pose2D& start, const std::vector<Pose2D>& waypoints, const RobotModel& robot) {
  Motion motion;
  motion.end_ = start;
  const auto turn_to = [&](double yaw) {
    const double delta = WrapAngle(yaw - motion.end_.yaw);
    if (std::abs(delta) < kNoTurn) return;
    Phase turn{Phase::Kind::kTurn, motion.end_, delta, 0.0, 0.0,
               TrapezoidProfile(std::abs(delta), robot.max_angular_speed_radps, robot.max_angular_accel_radps2), 0.0};
    motion.Add(turn);
  };
  for (size_t i = 0; i < waypoints.size(); ++i) {
    const Pose2D& goal = waypoints[i];
    const double distance = std::hypot(goal.x - motion.end_.x, goal.y - motion.end_.y);
    if (distance >= kSamePosition) {
      turn_to(std::atan2(goal.y - motion.end_.y, goal.x - motion.end_.x));
      Phase straight{Phase::Kind::kStraight, motion.end_, distance, 0.0, 0.0,
                     TrapezoidProfile(distance, robot.max_linear_speed_mps, robot.max_linear_accel_mps2), 0.0};
      motion.Add(straight);
    }
    const bool last = i + 1 == waypoints.size();
    const bool spin_next =
        !last && std::hypot(waypoints[i + 1].x - goal.x, waypoints[i + 1].y - goal.y) < kSamePosition;
    if (last || spin_next || distance < kSamePosition) turn_to(goal.yaw);
  }
  return motion;
}

Motion Motion::Drive(const Pose2D& start, double v, double w, double duration_s, const RobotModel& robot) {
  Motion motion;
  motion.end_ = start;
  v = std::clamp(v, -robot.max_linear_speed_mps, robot.max_linear_speed_mps);
  w = std::clamp(w, -robot.max_angular_speed_radps, robot.max_angular_speed_radps);
  // One normalised progress profile drives both velocities so the base follows the arc of
  // the command; its ramps are as long as the slower of the two axes needs.
  const double ramp = std::max(std::abs(v) / robot.max_linear_accel_mps2, std::abs(w) / robot.max_angular_accel_radps2);
  if (duration_s <= 0.0 || (v == 0.0 && w == 0.0)) return motion;
  const double t_ramp = std::min(ramp, 0.5 * duration_s);
  // Progress covered at unit speed with ramps t_ramp: the profile of distance D = duration - t_ramp
  // with speed 1 and acceleration 1 / t_ramp has exactly this duration.
  const double unit_distance = duration_s - t_ramp;
  const double accel = t_ramp > 0.0 ? 1.0 / t_ramp : 1e9;
  Phase arc{Phase::Kind::kArc, start, 0.0, 0.0, 0.0, TrapezoidProfile(unit_distance, 1.0, accel), 0.0};
  arc.amount = v;        // metres per unit of progress
  arc.angular = w;       // radians per unit of progress
  motion.Add(arc);
  return motion;
}

Pose2D Motion::PhaseAt(const Phase& phase, double t) const {
  const double s = phase.profile.Position(t);
  Pose2D p = phase.start;
  switch (phase.kind) {
    case Phase::Kind::kTurn:
      p.yaw = phase.start.yaw + (phase.amount < 0 ? -s : s);
      break;
    case Phase::Kind::kStraight:
      p.x += s * std::cos(phase.start.yaw);
      p.y += s * std::sin(phase.start.yaw);
      break;
    case Phase::Kind::kArc: {
      const double v = phase.amount, w = phase.angular;
      const double dtheta = w * s;
      if (std::abs(w) < 1e-9) {
        p.x += v * s * std::cos(phase.start.yaw);
        p.y += v * s * std::sin(phase.start.yaw);
      } else {
        p.x += v / w * (std::sin(phase.start.yaw + dtheta) - std::sin(phase.start.yaw));
        p.y -= v / w * (std::cos(phase.start.yaw + dtheta) - std::cos(phase.start.yaw));
      }
      p.yaw = phase.start.yaw + dtheta;
      break;
    }
  }
  return p;
}

const Motion::Phase* Motion::PhaseFor(double t) const {
  // The last phase starting at or before t (phases are in time order): a binary search, so
  // following a path of thousands of waypoints stays linear.
  auto it = std::upper_bound(phases_.begin(), phases_.end(), t, [](double v, const Phase& p) { return v < p.t0; });
  if (it == phases_.begin()) return &phases_.front();
  return &*(it - 1);
}

Pose2D Motion::At(double t) const {
  if (phases_.empty()) return end_;
  t = std::clamp(t, 0.0, duration_);
  const Phase& phase = *PhaseFor(t);
  return PhaseAt(phase, t - phase.t0);
}

double Motion::TravelledAt(double t) const {
  if (phases_.empty()) return 0.0;
  t = std::clamp(t, 0.0, duration_);
  const Phase& phase = *PhaseFor(t);
  const double s = phase.profile.Position(std::clamp(t - phase.t0, 0.0, phase.profile.duration()));
  double within = 0.0;
  if (phase.kind == Phase::Kind::kStraight) within = s;
  if (phase.kind == Phase::Kind::kArc) within = std::abs(phase.amount) * s;
  return phase.travelled0 + within;
}

}  // namespace save::sim
