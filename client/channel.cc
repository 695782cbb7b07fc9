#include "client/channel.h"

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <thread>

#include <grpcpp/support/client_interceptor.h>

#include "common/net_address.h"
#include "grpc/health/v1/health.grpc.pb.h"

namespace save::client {
namespace {

bool ReadFile(const std::string& path, const std::string& what, std::string* contents, std::string* error) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  if (in) text << in.rdbuf();
  if (!in || text.str().empty()) {
    *error = "cannot read the " + what + " '" + path + "'";
    return false;
  }
  *contents = text.str();
  return true;
}

/* Puts the bearer token on every call's metadata, whatever the channel's credentials (gRPC
   sends call credentials only over TLS, and the servers also accept a token on loopback). */
class TokenInterceptor final : public grpc::experimental::Interceptor {
 public:
  explicit TokenInterceptor(const std::string* value) : value_(value) {}
  void Intercept(grpc::experimental::InterceptorBatchMethods* methods) override {
    if (methods->QueryInterceptionHookPoint(grpc::experimental::InterceptionHookPoints::PRE_SEND_INITIAL_METADATA)) {
      methods->GetSendInitialMetadata()->insert({"authorization", *value_});
    }
    methods->Proceed();
  }

 private:
  const std::string* value_;
};

class TokenInterceptorFactory final : public grpc::experimental::ClientInterceptorFactoryInterface {
 public:
  explicit TokenInterceptorFactory(std::string token) : value_("Bearer " + std::move(token)) {}
  grpc::experimental::Interceptor* CreateClientInterceptor(grpc::experimental::ClientRpcInfo*) override {
    return new TokenInterceptor(&value_);
  }

 private:
  const std::string value_;   // lives as long as the channel, which owns the factory
};

}  // namespace

bool ClientSecurity::Load(std::string* error) {
  if (!token_file.empty()) {
    std::string text;
    if (!ReadFile(token_file, "token file", &text, error)) return false;
    token = text.substr(0, text.find_first_of("\r\n"));
    if (token.empty()) {
      *error = "the token file '" + token_file + "' holds no token on its first line";
      return false;
    }
  }
  if ((!tls_cert_file.empty() || !tls_key_file.empty() || !tls_server_name.empty()) && !tls()) {
    *error = "--tls-cert, --tls-key and --tls-server-name need --tls-ca (the CA that signed the servers' certificates)";
    return false;
  }
  if (tls_cert_file.empty() != tls_key_file.empty()) {
    *error = "mutual TLS needs both --tls-cert and --tls-key";
    return false;
  }
  std::string ignored;
  for (const std::string* file : {&tls_ca_file, &tls_cert_file, &tls_key_file}) {
    if (!file->empty() && !ReadFile(*file, "TLS file", &ignored, error)) return false;
  }
  return true;
}

bool ClientSecurity::SafeFor(const std::string& address, std::string* error) const {
  if (token.empty() || tls() || IsLoopbackAddress(address)) return true;
  *error = "refusing to send the token to " + address + " in the clear: give --tls-ca (docs/security.md)";
  return false;
}

void AddSecurityFlags(FlagParser* flags, ClientSecurity* security) {
  if (const char* env = std::getenv("SAVE_TOKEN_FILE")) security->token_file = env;
  flags->AddString("tls-ca", &security->tls_ca_file, "FILE.pem", "talk TLS, trusting servers this CA signed");
  flags->AddString("tls-cert", &security->tls_cert_file, "FILE.pem", "mutual TLS: this client's certificate");
  flags->AddString("tls-key", &security->tls_key_file, "FILE.pem", "mutual TLS: its private key");
  flags->AddString("tls-server-name", &security->tls_server_name, "NAME",
                   "the name the servers' certificates hold, when not the address's host");
  flags->AddString("token-file", &security->token_file, "FILE",
                   "send the bearer token on this file's first line (default: $SAVE_TOKEN_FILE)");
}

std::shared_ptr<grpc::Channel> MakeChannel(const std::string& address, const ClientSecurity& security) {
  grpc::ChannelArguments args;
  args.SetMaxReceiveMessageSize(64 << 20);
  args.SetMaxSendMessageSize(64 << 20);
  // gRPC backs off up to 2 minutes between reconnects by default; a robot wants its
  // restarted planner back within a second.
  args.SetInt(GRPC_ARG_INITIAL_RECONNECT_BACKOFF_MS, 100);
  args.SetInt(GRPC_ARG_MIN_RECONNECT_BACKOFF_MS, 100);
  args.SetInt(GRPC_ARG_MAX_RECONNECT_BACKOFF_MS, 1000);
  std::shared_ptr<grpc::ChannelCredentials> credentials = grpc::InsecureChannelCredentials();
  if (security.tls()) {
    grpc::SslCredentialsOptions ssl;
    std::string ignored;
    ReadFile(security.tls_ca_file, "", &ssl.pem_root_certs, &ignored);
    if (!security.tls_cert_file.empty()) {
      ReadFile(security.tls_cert_file, "", &ssl.pem_cert_chain, &ignored);
      ReadFile(security.tls_key_file, "", &ssl.pem_private_key, &ignored);
    }
    credentials = grpc::SslCredentials(ssl);
    if (!security.tls_server_name.empty()) args.SetSslTargetNameOverride(security.tls_server_name);
  }
  std::vector<std::unique_ptr<grpc::experimental::ClientInterceptorFactoryInterface>> interceptors;
  if (!security.token.empty()) interceptors.push_back(std::make_unique<TokenInterceptorFactory>(security.token));
  return grpc::experimental::CreateCustomChannelWithInterceptors(address, credentials, args, std::move(interceptors));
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

grpc::Status CallWithRetry(const RetryPolicy& policy, std::chrono::milliseconds timeout,
                           const std::function<grpc::Status(grpc::ClientContext*)>& call) {
  const auto give_up = std::chrono::steady_clock::now() +
                       std::chrono::milliseconds(static_cast<int64_t>(policy.reconnect_s * 1000));
  auto pause = std::chrono::milliseconds(50);
  for (int attempt = 0;; ++attempt) {
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + timeout);
    if (attempt > 0) context.set_wait_for_ready(true);
    const grpc::Status status = call(&context);
    if (status.error_code() != grpc::StatusCode::UNAVAILABLE || std::chrono::steady_clock::now() + pause > give_up) {
      return status;
    }
    std::this_thread::sleep_for(pause);
    pause = std::min(pause * 2, std::chrono::milliseconds(1000));
  }
}

}  // namespace save::client
