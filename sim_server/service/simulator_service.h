// The save.v1.Simulator service: validates each request, calls the Simulator core, and
// maps its results and errors to gRPC statuses. One world at a time; a mutex serialises
// every call that touches the simulation.
#pragma once

#include <mutex>
#include <string>

#include <grpcpp/grpcpp.h>

#include "save/v1/simulator.grpc.pb.h"
#include "sim_server/simulator.h"

namespace save::sim {

/* Settings of one simulator process; the `simulator:` section of its --config file. */
struct SimulatorSettings {
  std::string worlds_dir;   // where <name>.yaml world files are found
};

class SimulatorService final : public v1::Simulator::Service {
 public:
  explicit SimulatorService(SimulatorSettings settings);

  grpc::Status ListWorlds(grpc::ServerContext* context, const v1::ListWorldsRequest* request,
                          v1::ListWorldsResponse* response) override;
  grpc::Status LoadWorld(grpc::ServerContext* context, const v1::LoadWorldRequest* request,
                         v1::LoadWorldResponse* response) override;
  grpc::Status Reset(grpc::ServerContext* context, const v1::ResetRequest* request,
                     v1::ResetResponse* response) override;
  grpc::Status Capture(grpc::ServerContext* context, const v1::CaptureRequest* request,
                       grpc::ServerWriter<v1::CaptureResponse>* writer) override;
  grpc::Status ExecutePath(grpc::ServerContext* context, const v1::ExecutePathRequest* request,
                           grpc::ServerWriter<v1::ExecutePathProgress>* writer) override;
  grpc::Status Drive(grpc::ServerContext* context, const v1::DriveRequest* request,
                     v1::DriveResponse* response) override;
  grpc::Status GetGroundTruth(grpc::ServerContext* context, const v1::GetGroundTruthRequest* request,
                              v1::GetGroundTruthResponse* response) override;

 private:
  /* FAILED_PRECONDITION unless a world is loaded; call with mutex_ held. */
  grpc::Status RequireWorld() const;

  const SimulatorSettings settings_;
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
