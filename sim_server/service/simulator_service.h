// The save.v1.Simulator service: authenticates and validates each request, calls the
// Simulator core, and maps its results and errors to gRPC statuses. One world at a time; a
// mutex serialises every call that touches the simulation, and no stream is written while
// it is held: Capture renders under it and then streams, ExecutePath advances the motion
// one event at a time under it and streams each event after releasing it. A client that
// stops reading therefore stalls only its own motion, which ends ABORTED once it has read
// nothing for the stream idle limit, or when another call resets the world or starts a
// new motion (the latest motion command preempts the one under way).
#pragma once

#include <mutex>
#include <string>

#include <grpcpp/grpcpp.h>

#include "common/rpc/call_context.h"
#include "save/v1/simulator.grpc.pb.h"
#include "sim/simulator.h"
#include "sim/world/world_loader.h"

namespace save::sim {

/* Settings of one simulator process; the `simulator:` section of its --config file. */
struct SimulatorSettings {
  std::string worlds_dir;   // where <name>.yaml, <name>.world and <name>.sdf world files are found
  WorldLoadOptions world_options;   // how a Gazebo world's model:// URIs and missing meshes are handled
};

class SimulatorService final : public v1::Simulator::CallbackService {
 public:
  SimulatorService(SimulatorSettings settings, const rpc::CallContext& calls);

  grpc::ServerUnaryReactor* ListWorlds(grpc::CallbackServerContext* context, const v1::ListWorldsRequest* request,
                                       v1::ListWorldsResponse* response) override;
  grpc::ServerUnaryReactor* LoadWorld(grpc::CallbackServerContext* context, const v1::LoadWorldRequest* request,
                                      v1::LoadWorldResponse* response) override;
  grpc::ServerUnaryReactor* Reset(grpc::CallbackServerContext* context, const v1::ResetRequest* request,
                                  v1::ResetResponse* response) override;
  grpc::ServerWriteReactor<v1::CaptureResponse>* Capture(grpc::CallbackServerContext* context,
                                                         const v1::CaptureRequest* request) override;
  grpc::ServerWriteReactor<v1::ExecutePathProgress>* ExecutePath(grpc::CallbackServerContext* context,
                                                                 const v1::ExecutePathRequest* request) override;
  grpc::ServerUnaryReactor* Drive(grpc::CallbackServerContext* context, const v1::DriveRequest* request,
                                  v1::DriveResponse* response) override;
  grpc::ServerUnaryReactor* GetGroundTruth(grpc::CallbackServerContext* context,
                                           const v1::GetGroundTruthRequest* request,
                                           v1::GetGroundTruthResponse* response) override;

 private:
  /* FAILED_PRECONDITION unless a world is loaded; call with mutex_ held. */
  grpc::Status RequireWorld() const;
  grpc::Status Load(const v1::LoadWorldRequest& request, v1::LoadWorldResponse* response);

  const SimulatorSettings settings_;
  const rpc::CallContext calls_;
  std::mutex mutex_;   // guards sim_: one call at a time drives the simulation
  Simulator sim_;
};

/* Field checks of the requests, exposed for the unit tests. */
grpc::Status CheckLoadWorld(const v1::LoadWorldRequest& request);
grpc::Status CheckExecutePath(const v1::ExecutePathRequest& request);
grpc::Status CheckDrive(const v1::DriveRequest& request);
grpc::Status CheckGetGroundTruth(const v1::GetGroundTruthRequest& request);

/* The messages of one capture: a chunk each, the first also carrying the laser scan,
   pose and time. Shared by Capture and ExecutePath. */
std::vector<v1::CaptureResponse> CaptureMessages(const CaptureData& capture, const Simulator& sim);

}  // namespace save::sim
