#include "client/relay.h"

namespace save::client {

grpc::Status TakeCapture(v1::Simulator::Stub& sim, std::vector<v1::CaptureResponse>* messages,
                         std::chrono::milliseconds timeout) {
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + timeout);
  auto reader = sim.Capture(&context, v1::CaptureRequest());
  v1::CaptureResponse message;
  messages->clear();
  while (reader->Read(&message)) messages->push_back(message);
  return reader->Finish();
}

grpc::Status IntegrateCapture(v1::Planner::Stub& planner, const std::string& session,
                              const std::vector<v1::CaptureResponse>& messages, v1::IntegrateScanResponse* response,
                              std::chrono::milliseconds timeout) {
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + timeout);
  auto writer = planner.IntegrateScan(&context, response);
  v1::IntegrateScanRequest request;
  request.set_session_id(session);
  for (const auto& message : messages) {
    *request.mutable_chunk() = message.chunk();
    if (!writer->Write(request)) break;   // the server ended the call early: Finish says why
  }
  writer->WritesDone();
  return writer->Finish();
}

}  // namespace save::client
