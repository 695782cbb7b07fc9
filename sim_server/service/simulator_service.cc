#include "sim_server/service/simulator_service.h"

#include <map>

#include "common/log.h"
#include "common/yaml_file.h"
#include "common/rpc/cloud_chunks.h"
#include "common/rpc/proto_convert.h"
#include "common/rpc/stream_writer.h"
#include "common/rpc/validate.h"
#include "sim/world/world_loader.h"

namespace save::sim {

namespace {

using rpc::ToProto;   // the shared overloads next to the local ones

using rpc::CheckInRange;
using rpc::FieldError;
using rpc::InvalidField;

constexpr size_t kMaxPathPoses = 100'000;

void ToProto(const Aabb3& in, v1::Aabb* out) {
  rpc::ToProto(in.min, out->mutable_min());
  rpc::ToProto(in.max, out->mutable_max());
}

v1::Pose ToProto(const Eigen::Isometry3d& X) {
  v1::Pose pose;
  rpc::ToProto(X, &pose);
  return pose;
}

void ToProto(const MotionReport& in, v1::MotionResult* out) {
  switch (in.end) {
    case MotionEnd::kReached: out->set_outcome(v1::MOTION_OUTCOME_REACHED); break;
    case MotionEnd::kCollision: out->set_outcome(v1::MOTION_OUTCOME_COLLISION); break;
    case MotionEnd::kAborted: out->set_outcome(v1::MOTION_OUTCOME_ABORTED); break;
  }
  ToProto(in.final_pose, out->mutable_final_pose());
  out->set_travelled_m(in.travelled_m);
  out->set_sim_time_s(in.sim_time_s);
  out->set_detail(in.detail);
}

}  // namespace

grpc::Status CheckLoadWorld(const v1::LoadWorldRequest& request) {
  SAVE_RETURN_IF_ERROR(rpc::CheckIdentifier("world", request.world(), false));
  RobotModel robot;
  CameraModel camera;
  LaserModel laser;
  SAVE_RETURN_IF_ERROR(rpc::ResolveRobot("robot", request.robot(), &robot));
  SAVE_RETURN_IF_ERROR(rpc::ResolveCamera("camera", request.camera(), &camera));
  return rpc::ResolveLaser("laser", request.laser(), &laser);
}

grpc::Status CheckExecutePath(const v1::ExecutePathRequest& request) {
  if (request.path().empty()) return InvalidField("path", "needs at least one pose");
  if (static_cast<size_t>(request.path_size()) > kMaxPathPoses) {
    return FieldError(grpc::StatusCode::RESOURCE_EXHAUSTED, "path",
                      std::to_string(request.path_size()) + " poses exceed the limit of " + std::to_string(kMaxPathPoses));
  }
  for (int i = 0; i < request.path_size(); ++i) {
    SAVE_RETURN_IF_ERROR(rpc::CheckPose2D("path[" + std::to_string(i) + "]", true, request.path(i), true));
  }
  SAVE_RETURN_IF_ERROR(CheckInRange("capture_rate_hz", request.capture_rate_hz(), 0.0, 100.0));
  SAVE_RETURN_IF_ERROR(CheckInRange("pose_rate_hz", request.pose_rate_hz(), 0.0, 1000.0));
  return CheckInRange("timeout_sim_s", request.timeout_sim_s(), 0.0, 1e7);
}

grpc::Status CheckDrive(const v1::DriveRequest& request) {
  SAVE_RETURN_IF_ERROR(rpc::CheckFinite("linear_mps", request.linear_mps()));
  SAVE_RETURN_IF_ERROR(rpc::CheckFinite("angular_radps", request.angular_radps()));
  SAVE_RETURN_IF_ERROR(rpc::CheckFinite("duration_s", request.duration_s()));
  if (request.duration_s() <= 0.0 || request.duration_s() > 10.0) {
    return InvalidField("duration_s", "must be in (0, 10] (got " + std::to_string(request.duration_s()) + ")");
  }
  return grpc::Status::OK;
}

grpc::Status CheckGetGroundTruth(const v1::GetGroundTruthRequest& request) {
  SAVE_RETURN_IF_ERROR(rpc::CheckFinite("resolution_m", request.resolution_m()));
  if (request.resolution_m() < 0.01 || request.resolution_m() > 1.0) {
    return InvalidField("resolution_m", "must be in [0.01, 1] (got " + std::to_string(request.resolution_m()) + ")");
  }
  return grpc::Status::OK;
}

std::vector<v1::CaptureResponse> CaptureMessages(const CaptureData& capture, const Simulator& sim) {
  const WorldSpec& world = sim.world();
  std::map<uint32_t, std::string> classes;
  for (const uint32_t id : capture.image.point_ids) {
    if (id == 0 || classes.count(id)) continue;
    if (const ObjectSpec* object = world.FindObject(id)) classes[id] = object->class_name;
  }
  const v1::Pose sensor_pose = ToProto(sim.camera().CameraPose(capture.robot_pose));
  auto chunks = rpc::SplitCloud(world.name + "/capture-" + std::to_string(capture.sequence), sensor_pose,
                                capture.sim_time_s, capture.image.xyz_W.data(), capture.image.point_ids.data(),
                                capture.image.point_ids.size(), classes);
  std::vector<v1::CaptureResponse> messages(chunks.size());
  for (size_t i = 0; i < chunks.size(); ++i) messages[i].mutable_chunk()->Swap(&chunks[i]);   // moved, not copied
  v1::CaptureResponse& first = messages.front();
  ToProto(capture.robot_pose, first.mutable_robot_pose());
  first.set_sim_time_s(capture.sim_time_s);
  if (!capture.laser_ranges.empty()) {
    const LaserModel& laser = world.laser;
    v1::LaserScan* scan = first.mutable_laser();
    scan->set_angle_min_rad(laser.angle_min_rad);
    scan->set_angle_step_rad(laser.AngleStepRad());
    scan->set_range_min_m(laser.range_min_m);
    scan->set_range_max_m(laser.range_max_m);
    scan->mutable_ranges()->Add(capture.laser_ranges.begin(), capture.laser_ranges.end());
    Eigen::Isometry3d X_WL = Eigen::Isometry3d::Identity();
    X_WL.translation() = Eigen::Vector3d(capture.robot_pose.x, capture.robot_pose.y, laser.height_m);
    X_WL.linear() = Eigen::AngleAxisd(capture.robot_pose.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    *scan->mutable_sensor_pose() = ToProto(X_WL);
  }
  return messages;
}

SimulatorService::SimulatorService(SimulatorSettings settings, const rpc::CallContext& calls)
    : settings_(std::move(settings)), calls_(calls) {}

grpc::Status SimulatorService::RequireWorld() const {
  if (sim_.loaded()) return grpc::Status::OK;
  return grpc::Status(grpc::StatusCode::FAILED_PRECONDITION, "no world is loaded: call LoadWorld first");
}

grpc::ServerUnaryReactor* SimulatorService::ListWorlds(grpc::CallbackServerContext* context,
                                                       const v1::ListWorldsRequest*, v1::ListWorldsResponse* response) {
  return rpc::Unary(calls_, context, [=](const std::string&) {
    std::vector<std::string> errors;
    for (const WorldEntry& entry : ScanWorlds(settings_.worlds_dir, &errors, settings_.world_options)) {
      v1::WorldSummary* world = response->add_worlds();
      world->set_name(entry.name);
      world->set_description(entry.description);
      world->set_num_objects(entry.num_objects);
    }
    for (const std::string& e : errors) SAVE_LOG(kWarning) << "ListWorlds: skipping " << e;
    return grpc::Status::OK;
  });
}

grpc::ServerUnaryReactor* SimulatorService::LoadWorld(grpc::CallbackServerContext* context,
                                                      const v1::LoadWorldRequest* request,
                                                      v1::LoadWorldResponse* response) {
  return rpc::Unary(calls_, context, [=](const std::string&) { return Load(*request, response); });
}

grpc::Status SimulatorService::Load(const v1::LoadWorldRequest& request, v1::LoadWorldResponse* response) {
  SAVE_RETURN_IF_ERROR(CheckLoadWorld(request));
  // The world's own file, found by its name: the others are not read (a Gazebo world's
  // SDF costs 100 ms and more to parse).
  std::string two;
  const std::string path = FindWorldFile(settings_.worlds_dir, request.world(), &two);
  if (!two.empty()) {
    SAVE_LOG(kWarning) << "LoadWorld: " << two;
    return FieldError(grpc::StatusCode::FAILED_PRECONDITION, "world",
                      "the server has two files of world '" + request.world() + "' (its log says which)");
  }
  if (path.empty()) {
    std::vector<std::string> errors;
    std::string known;
    for (const WorldEntry& entry : ScanWorlds(settings_.worlds_dir, &errors, settings_.world_options)) {
      known += (known.empty() ? "" : ", ") + entry.name;
    }
    // The server's directories are its own business: the client learns the names only.
    return FieldError(grpc::StatusCode::NOT_FOUND, "world", "no world '" + request.world() + "' (known: " + known + ")");
  }
  WorldSpec world;
  try {
    world = LoadWorldFile(path, settings_.world_options);
  } catch (const std::exception& e) {   // YamlError, and whatever a library throws on a strange file
    SAVE_LOG(kWarning) << "LoadWorld '" << request.world() << "': " << e.what();
    return grpc::Status(grpc::StatusCode::FAILED_PRECONDITION,
                        "the file of world '" + request.world() + "' is malformed (the server's log says where)");
  }
  SAVE_RETURN_IF_ERROR(rpc::ResolveRobot("robot", request.robot(), &world.robot));
  SAVE_RETURN_IF_ERROR(rpc::ResolveCamera("camera", request.camera(), &world.camera));
  SAVE_RETURN_IF_ERROR(rpc::ResolveLaser("laser", request.laser(), &world.laser));

  std::lock_guard<std::mutex> lock(mutex_);
  std::string error;
  if (!sim_.LoadWorld(std::move(world), &error)) return grpc::Status(grpc::StatusCode::FAILED_PRECONDITION, error);
  sim_.set_seed(request.seed());
  sim_.Reset();
  const WorldSpec& loaded = sim_.world();
  response->set_world(loaded.name);
  for (const ObjectSpec& object : loaded.objects) {
    v1::WorldObject* o = response->add_objects();
    o->set_instance_id(object.id);
    o->set_name(object.name);
    o->set_class_name(object.class_name);
    ToProto(Pose2D{object.pose.x, object.pose.y, object.pose.yaw}, o->mutable_pose());
    o->set_z(object.pose.z);
    ToProto(ObjectBoundsW(object), o->mutable_box());
  }
  ToProto(loaded.spawn, response->mutable_spawn());
  ToProto(loaded.Bounds(), response->mutable_bounds());
  rpc::ToProto(loaded.robot, response->mutable_robot());
  rpc::ToProto(loaded.camera, response->mutable_camera());
  rpc::ToProto(loaded.laser, response->mutable_laser());
  return grpc::Status::OK;
}

grpc::ServerUnaryReactor* SimulatorService::Reset(grpc::CallbackServerContext* context, const v1::ResetRequest*,
                                                  v1::ResetResponse* response) {
  return rpc::Unary(calls_, context, [=](const std::string&) {
    std::lock_guard<std::mutex> lock(mutex_);
    SAVE_RETURN_IF_ERROR(RequireWorld());
    sim_.Reset();
    ToProto(sim_.pose(), response->mutable_robot_pose());
    response->set_sim_time_s(sim_.sim_time_s());
    return grpc::Status::OK;
  });
}

grpc::ServerWriteReactor<v1::CaptureResponse>* SimulatorService::Capture(grpc::CallbackServerContext* context,
                                                                        const v1::CaptureRequest* request) {
  using Writer = rpc::StreamWriter<v1::CaptureResponse>;
  std::string principal;
  const grpc::Status auth = calls_.Authenticate(*context, &principal);
  if (!auth.ok()) return Writer::Refuse(auth);
  return Writer::Start(calls_.pool, calls_.watchdog, context, calls_.stream_idle, [this, request](Writer::Batch* batch) {
    std::lock_guard<std::mutex> lock(mutex_);
    SAVE_RETURN_IF_ERROR(RequireWorld());
    for (auto& message : CaptureMessages(sim_.Capture(!request->skip_laser()), sim_)) {
      batch->messages.push_back(std::move(message));
    }
    batch->last = true;
    return grpc::Status::OK;
  });
}

grpc::ServerWriteReactor<v1::ExecutePathProgress>* SimulatorService::ExecutePath(grpc::CallbackServerContext* context,
                                                                                 const v1::ExecutePathRequest* request) {
  using Writer = rpc::StreamWriter<v1::ExecutePathProgress>;
  std::string principal;
  const grpc::Status auth = calls_.Authenticate(*context, &principal);
  if (!auth.ok()) return Writer::Refuse(auth);
  // The motion's id once started; 0 before. Shared by the producer and the abandon hook,
  // which never run at once (the writer calls abandon only when no batch is produced).
  auto motion = std::make_shared<uint64_t>(0);
  return Writer::Start(
      calls_.pool, calls_.watchdog, context, calls_.stream_idle,
      [this, request, motion](Writer::Batch* batch) {
        if (*motion == 0) SAVE_RETURN_IF_ERROR(CheckExecutePath(*request));
        std::lock_guard<std::mutex> lock(mutex_);
        if (*motion == 0) {
          SAVE_RETURN_IF_ERROR(RequireWorld());
          std::vector<Pose2D> path;
          for (const v1::Pose2D& p : request->path()) path.push_back({p.x(), p.y(), p.yaw()});
          PathOptions options;
          options.capture_rate_hz =
              request->no_captures() ? 0.0 : request->capture_rate_hz() > 0 ? request->capture_rate_hz() : 1.0;
          options.pose_rate_hz = request->pose_rate_hz() > 0 ? request->pose_rate_hz() : 5.0;
          options.timeout_sim_s = request->timeout_sim_s();
          *motion = sim_.StartPath(path, options);
        }
        const Simulator::Step step = sim_.Advance(*motion);
        switch (step.kind) {
          case Simulator::Step::Kind::kPose: {
            v1::ExecutePathProgress& progress = batch->messages.emplace_back();
            ToProto(step.event.pose, progress.mutable_pose());
            progress.set_sim_time_s(step.event.sim_time_s);
            break;
          }
          case Simulator::Step::Kind::kCapture:
            for (auto& message : CaptureMessages(*step.event.capture, sim_)) {
              v1::ExecutePathProgress& progress = batch->messages.emplace_back();
              *progress.mutable_capture() = std::move(message);
              progress.set_sim_time_s(step.event.sim_time_s);
            }
            break;
          case Simulator::Step::Kind::kEnd: {
            v1::ExecutePathProgress& last = batch->messages.emplace_back();
            ToProto(step.report, last.mutable_result());
            last.set_sim_time_s(step.report.sim_time_s);
            batch->last = true;
            *motion = 0;
            break;
          }
        }
        return grpc::Status::OK;
      },
      [this, motion](const grpc::Status& why) {
        std::lock_guard<std::mutex> lock(mutex_);
        if (*motion != 0) sim_.Abort(*motion, "the stream ended: " + why.error_message());
      });
}

grpc::ServerUnaryReactor* SimulatorService::Drive(grpc::CallbackServerContext* context, const v1::DriveRequest* request,
                                                  v1::DriveResponse* response) {
  return rpc::Unary(calls_, context, [=](const std::string&) {
    SAVE_RETURN_IF_ERROR(CheckDrive(*request));
    std::lock_guard<std::mutex> lock(mutex_);
    SAVE_RETURN_IF_ERROR(RequireWorld());
    ToProto(sim_.Drive(request->linear_mps(), request->angular_radps(), request->duration_s()), response->mutable_result());
    return grpc::Status::OK;
  });
}

grpc::ServerUnaryReactor* SimulatorService::GetGroundTruth(grpc::CallbackServerContext* context,
                                                           const v1::GetGroundTruthRequest* request,
                                                           v1::GetGroundTruthResponse* response) {
  return rpc::Unary(calls_, context, [=](const std::string&) {
    SAVE_RETURN_IF_ERROR(CheckGetGroundTruth(*request));
    std::lock_guard<std::mutex> lock(mutex_);
    SAVE_RETURN_IF_ERROR(RequireWorld());
    const WorldSpec& world = sim_.world();
    std::vector<uint32_t> ids(request->instance_ids().begin(), request->instance_ids().end());
    for (size_t i = 0; i < ids.size(); ++i) {
      if (world.FindObject(ids[i]) == nullptr) {
        return FieldError(grpc::StatusCode::NOT_FOUND, "instance_ids[" + std::to_string(i) + "]",
                          "no object " + std::to_string(ids[i]) + " in world '" + world.name + "'");
      }
    }
    response->set_resolution_m(request->resolution_m());
    for (const ObjectSurface& surface : SurfaceVoxels(world, request->resolution_m(), ids)) {
      const ObjectSpec& object = *world.FindObject(surface.instance_id);
      v1::ObjectTruth* truth = response->add_objects();
      truth->set_instance_id(object.id);
      truth->set_name(object.name);
      truth->set_class_name(object.class_name);
      truth->set_voxel_count(surface.keys.size());
      ToProto(ObjectBoundsW(object), truth->mutable_box());
      if (request->include_keys()) {
        std::string* keys = truth->mutable_keys();
        keys->reserve(6 * surface.keys.size());
        for (const VoxelKey& k : surface.keys) AppendPackedKey(k, keys);
      }
    }
    return grpc::Status::OK;
  });
}

}  // namespace save::sim
