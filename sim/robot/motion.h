// Time-parameterised motions of the differential-drive base.
//
// A path is followed as the original robot's navigation did it with a diff-drive base:
// for each waypoint, turn in place towards it, drive straight to it, and turn in place to
// its yaw when it is the last waypoint or the next one shares its position (an in-place
// turn, e.g. a look-around spin). Every turn and every straight leg starts and ends at
// rest with a trapezoidal speed profile under the robot's speed and acceleration limits.
// Turns take the short way round (|turn| <= pi).
//
// Drive() is the teleoperation motion: a constant velocity command (v, w), clipped to
// the limits, ramped up from rest and down to rest within the duration.
#pragma once

#include <vector>

#include "common/pose2d.h"
#include "common/robot_models.h"

namespace save::sim {

/* Rest-to-rest motion over `distance` (> 0) with speed and acceleration limits. */
struct TrapezoidProfile {
  TrapezoidProfile(double distance, double max_speed, double max_accel);
  double duration() const { return duration_; }
  /* Distance covered after t seconds, t clamped to [0, duration]. */
  double Position(double t) const;

 private:
  double distance_, speed_, accel_, t_ramp_, duration_;
};

class Motion {
 public:
  /* The motion from `start` along `waypoints` (at least one) for `robot`. */
  static Motion FollowPath(const Pose2D& start, const std::vector<Pose2D>& waypoints, const RobotModel& robot);
  /* The velocity command (v m/s forward, w rad/s) for `duration_s`. */
  static Motion Drive(const Pose2D& start, double v, double w, double duration_s, const RobotModel& robot);

  double duration() const { return duration_; }
  /* The base pose at time t in [0, duration] (clamped). */
  Pose2D At(double t) const;
  /* Distance the base centre travelled by time t. */
  double TravelledAt(double t) const;
  const Pose2D& end() const { return end_; }

 private:
  struct Phase {
    enum class Kind { kTurn, kStraight, kArc } kind;
    Pose2D start;
    double amount = 0.0;        // radians (turn), metres (straight), or the arc's distance
    double angular = 0.0;       // kArc: radians turned per metre (w / v), or total turn when v = 0
    double t0 = 0.0;            // start time within the motion
    TrapezoidProfile profile{0.0, 1.0, 1.0};
    double travelled0 = 0.0;    // distance travelled before the phase
  };
  void Add(Phase phase);
  const Phase* PhaseFor(double t) const;
  Pose2D PhaseAt(const Phase& phase, double t) const;

  std::vector<Phase> phases_;
  double duration_ = 0.0;
  Pose2D end_;
};

}  // namespace save::sim
