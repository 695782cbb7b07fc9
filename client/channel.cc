#include "client/channel.h"

#include "grpc/health/v1/health.grpc.pb.h"

namespace save::client {

std::shared_ptr<grpc::Channel> MakeChannel(const std::string& address) {
  grpc::ChannelArguments args;
  args.SetMaxReceiveMessageSize(64 << 20);
  args.SetMaxSendMessageSize(64 << 20);
  return grpc::CreateCustomChannel(address, grpc::InsecureChannelCredentials(), args);
}

HealthAnswer CheckHealth(grpc::Channel& channel, const std::string& service, std::chrono::milliseconds timeout) {
  auto stub = grpc::health::v1::Health::NewStub(std::shared_ptr<grpc::Channel>(&channel, [](grpc::Channel*) {}));
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + timeout);
  grpc::health::v1::HealthCheckRequest request;
  request.set_service(service);
  grpc::health::v1::HealthCheckResponse response;
  const grpc::Status status = stub->Check(&context, request, &response);
  if (!status.ok()) {
    const bool reached = status.error_code() == grpc::StatusCode::NOT_FOUND;
    return {reached, reached ? "UNKNOWN_SERVICE" : "unreachable (" + status.error_message() + ")"};
  }
  return {true, grpc::health::v1::HealthCheckResponse::ServingStatus_Name(response.status())};
}

}  // namespace save::client
