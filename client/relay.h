// Moving captures from the simulator (or a robot driver) into a planner session: the
// client relays them, the planner never talks to the simulator.
#pragma once

#include <chrono>
#include <string>
#include <vector>

#include "save/v1/planner.grpc.pb.h"
#include "save/v1/simulator.grpc.pb.h"

namespace save::client {

/* One Capture call: all its messages, in order. */
grpc::Status TakeCapture(v1::Simulator::Stub& sim, std::vector<v1::CaptureResponse>* messages,
                         std::chrono::milliseconds timeout = std::chrono::seconds(60));

/* Streams the chunks of one capture into `session` with IntegrateScan. */
grpc::Status IntegrateCapture(v1::Planner::Stub& planner, const std::string& session,
                              const std::vector<v1::CaptureResponse>& messages, v1::IntegrateScanResponse* response,
                              std::chrono::milliseconds timeout = std::chrono::seconds(60));

}  // namespace save::client
