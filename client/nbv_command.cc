#include <cmath>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "client/channel.h"
#include "client/commands.h"
#include "common/flags.h"
#include "common/rpc/status_name.h"
#include "save/v1/planner.grpc.pb.h"

namespace save::client {
namespace {

/* "x,y,yaw" in metres and radians; false unless three finite numbers. */
bool ParsePose(const std::string& text, v1::Pose2D* pose) {
  double x = 0, y = 0, yaw = 0;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%lf,%lf,%lf%c", &x, &y, &yaw, &tail) != 3) return false;
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(yaw)) return false;
  pose->set_x(x);
  pose->set_y(y);
  pose->set_yaw(yaw);
  return true;
}

std::string Pose(const v1::Pose2D& p) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(2) << "(" << p.x() << ", " << p.y() << ", yaw " << p.yaw() << ")";
  return s.str();
}

void Print(const v1::NextBestViewResponse& r, std::ostream& out) {
  out << std::fixed << std::setprecision(2);
  if (r.done()) {
    out << "DONE " << v1::DoneReason_Name(r.done_reason()) << ": " << r.done_detail() << "\n";
    return;
  }
  out << "decision " << r.decision_id() << " (" << r.strategy() << "): " << v1::GoalKind_Name(r.goal_kind()) << "\n";
  if (r.target_instance_id() != 0) out << "target   object " << r.target_instance_id() << " (" << r.target_class() << ")\n";
  out << "goal     " << Pose(r.goal()) << "\n";
  if (r.has_correction()) {
    const v1::TargetCorrection& c = r.correction();
    out << "circle   centre (" << c.centre().x() << ", " << c.centre().y() << "), radius " << c.radius_m() << " m, distance "
        << c.distance_m() << " m, ontology " << (c.ontology_used() ? "used" : "not used");
    if (!c.note().empty()) out << " - " << c.note();
    out << "\n";
  }
  if (r.candidates_size() > 0) {
    out << "candidates (best gain first):\n";
    for (const v1::Candidate& c : r.candidates()) {
      out << "  " << std::setw(28) << std::left << Pose(c.base_pose()) << std::right << " gain " << std::setw(10)
          << c.gain() << "  " << v1::Reachability_Name(c.reachability());
      if (!c.detail().empty()) out << " - " << c.detail();
      out << "\n";
    }
  }
  out << "path     " << r.path_size() << " poses:";
  for (const v1::Pose2D& p : r.path()) out << " " << Pose(p);
  out << "\ntimings  candidates " << r.timings().candidates_ms() << " ms, gain " << r.timings().gain_ms()
      << " ms, reachability " << r.timings().reachability_ms() << " ms, total " << r.timings().total_ms() << " ms\n";
}

}  // namespace

int RunNbv(int argc, const char* const* argv) {
  std::string planner = kDefaultPlannerAddress, session, pose_text, strategy, metric;
  double timeout_s = 10.0;
  FlagParser flags("save nbv",
                   "Asks the planner for one NextBestView decision for a session and prints it:\n"
                   "the goal, the target and its circle, every candidate with its gain and\n"
                   "reachability, the path and the timings. For wiring your own robot to the planner.");
  flags.AddString("planner", &planner, "HOST:PORT", "the planning server");
  flags.AddString("session", &session, "ID", "the session holding the robot's map (required)");
  flags.AddString("pose", &pose_text, "X,Y,YAW", "the robot's base pose, metres and radians (required)");
  flags.AddString("strategy", &strategy, "NAME", "a strategy the planner knows (save strategies lists them; default: the planner's first)");
  flags.AddString("gain-metric", &metric, "NAME", "information-gain metric (default: the planner's)");
  flags.AddDouble("timeout-s", &timeout_s, "S", "deadline of the call");
  ClientSecurity security;
  AddSecurityFlags(&flags, &security);
  flags.SetEpilog(
      "Example: save nbv --session robot --pose 1.0,0.5,1.57 --strategy ave\n"
      "The decision is not executed: report it with ReportOutcome once the robot has moved.\n"
      "Exit codes: 0 on an answer (a goal or DONE), 1 when the call fails, 2 on a usage error.\n");
  if (const int code = flags.ParseOrExit(argc, argv, 2); code >= 0) return code;
  v1::NextBestViewRequest request;
  if (session.empty()) return flags.UsageError("--session is required");
  if (pose_text.empty()) return flags.UsageError("--pose is required");
  if (!ParsePose(pose_text, request.mutable_robot_pose())) return flags.UsageError("--pose must be X,Y,YAW (got '" + pose_text + "')");
  if (!(timeout_s > 0 && timeout_s <= 600)) return flags.UsageError("--timeout-s must be in (0, 600]");
  std::string security_error;
  if (!security.Load(&security_error) || !security.SafeFor(planner, &security_error)) {
    return flags.UsageError(security_error);
  }
  request.set_session_id(session);
  request.set_strategy(strategy);
  request.set_gain_metric(metric);
  auto stub = v1::Planner::NewStub(MakeChannel(planner, security));
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::milliseconds(static_cast<int64_t>(timeout_s * 1000)));
  v1::NextBestViewResponse response;
  const grpc::Status status = stub->NextBestView(&context, request, &response);
  if (!status.ok()) {
    std::cerr << "save nbv: NextBestView failed: " << rpc::StatusCodeName(status.error_code()) << ": " << status.error_message()
              << "\n";
    return 1;
  }
  Print(response, std::cout);
  return 0;
}

}  // namespace save::client
