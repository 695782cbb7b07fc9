#include "common/rpc/service_host.h"

#include <pthread.h>
#include <signal.h>

#include <atomic>
#include <chrono>
#include <thread>
#include <cstdio>
#include <fstream>

#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/health_check_service_interface.h>
#include <grpcpp/support/server_interceptor.h>

#include "common/log.h"
#include "common/parallel.h"

namespace save::rpc {
namespace {

const char* CodeName(grpc::StatusCode code) {
  switch (code) {
    case grpc::OK: return "OK";
    case grpc::CANCELLED: return "CANCELLED";
    case grpc::UNKNOWN: return "UNKNOWN";
    case grpc::INVALID_ARGUMENT: return "INVALID_ARGUMENT";
    case grpc::DEADLINE_EXCEEDED: return "DEADLINE_EXCEEDED";
    case grpc::NOT_FOUND: return "NOT_FOUND";
    case grpc::ALREADY_EXISTS: return "ALREADY_EXISTS";
    case grpc::PERMISSION_DENIED: return "PERMISSION_DENIED";
    case grpc::RESOURCE_EXHAUSTED: return "RESOURCE_EXHAUSTED";
    case grpc::FAILED_PRECONDITION: return "FAILED_PRECONDITION";
    case grpc::ABORTED: return "ABORTED";
    case grpc::OUT_OF_RANGE: return "OUT_OF_RANGE";
    case grpc::UNIMPLEMENTED: return "UNIMPLEMENTED";
    case grpc::INTERNAL: return "INTERNAL";
    case grpc::UNAVAILABLE: return "UNAVAILABLE";
    case grpc::DATA_LOSS: return "DATA_LOSS";
    case grpc::UNAUTHENTICATED: return "UNAUTHENTICATED";
    default: return "?";
  }
}

/* Writes "METHOD STATUS DURATIONms" when a call sends its status, and counts the call
   as in flight for as long as it exists (gRPC destroys it when the call is over). */
class RequestLogInterceptor final : public grpc::experimental::Interceptor {
 public:
  RequestLogInterceptor(grpc::experimental::ServerRpcInfo* info, std::atomic<int>* in_flight)
      : method_(info->method()), start_(std::chrono::steady_clock::now()), in_flight_(in_flight) {
    in_flight_->fetch_add(1);
  }
  ~RequestLogInterceptor() override { in_flight_->fetch_sub(1); }

  void Intercept(grpc::experimental::InterceptorBatchMethods* methods) override {
    if (methods->QueryInterceptionHookPoint(grpc::experimental::InterceptionHookPoints::PRE_SEND_STATUS)) {
      const grpc::Status status = methods->GetSendStatus();
      const double ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start_).count();
      auto line = LogLine(status.ok() || status.error_code() == grpc::NOT_FOUND ? LogLevel::kInfo : LogLevel::kWarning);
      line << "rpc " << method_ << " " << CodeName(status.error_code()) << " " << ms << "ms";
      if (!status.ok()) line << " \"" << status.error_message() << "\"";
    }
    methods->Proceed();
  }

 private:
  std::string method_;
  std::chrono::steady_clock::time_point start_;
  std::atomic<int>* in_flight_;
};

class RequestLogFactory final : public grpc::experimental::ServerInterceptorFactoryInterface {
 public:
  explicit RequestLogFactory(std::atomic<int>* in_flight) : in_flight_(in_flight) {}
  grpc::experimental::Interceptor* CreateServerInterceptor(grpc::experimental::ServerRpcInfo* info) override {
    // Health checks from probes would drown the log; everything else is logged.
    if (std::string(info->method()).rfind("/grpc.health.", 0) == 0) return nullptr;
    return new RequestLogInterceptor(info, in_flight_);
  }

 private:
  std::atomic<int>* in_flight_;
};

}  // namespace

void ReadServerOptions(const YamlFile& file, ServerOptions* options) {
  const YAML::Node server = file.root["server"];
  if (!server) return;
  CheckKeys(file, server, {"listen", "max_threads", "max_message_mib", "shutdown_grace_s", "compute_threads"}, "server");
  options->listen = ReadString(file, server, "listen", options->listen);
  const int64_t threads = ReadInt(file, server, "max_threads", options->max_threads);
  if (threads < 2 || threads > 256) throw YamlError(Where(file, server["max_threads"]) + ": 'max_threads': must be in [2, 256]");
  options->max_threads = static_cast<int>(threads);
  const int64_t mib = ReadInt(file, server, "max_message_mib", options->max_message_bytes >> 20);
  if (mib < 4 || mib > 1024) throw YamlError(Where(file, server["max_message_mib"]) + ": 'max_message_mib': must be in [4, 1024]");
  options->max_message_bytes = static_cast<int>(mib << 20);
  const int64_t compute = ReadInt(file, server, "compute_threads", options->compute_threads);
  if (compute < 0 || compute > 64) {
    throw YamlError(Where(file, server["compute_threads"]) + ": 'compute_threads': must be in [0, 64]");
  }
  options->compute_threads = static_cast<int>(compute);
  options->shutdown_grace_s = ReadDouble(file, server, "shutdown_grace_s", options->shutdown_grace_s);
  if (options->shutdown_grace_s < 0 || options->shutdown_grace_s > 600) {
    throw YamlError(Where(file, server["shutdown_grace_s"]) + ": 'shutdown_grace_s': must be in [0, 600]");
  }
}

void ExitProcess(int code) {
  std::fflush(nullptr);
  std::_Exit(code);
}

void BlockShutdownSignals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
}

ServiceHost::ServiceHost(ServerOptions options, std::string program)
    : options_(std::move(options)), program_(std::move(program)) {}

ServiceHost::~ServiceHost() { Shutdown(); }

void ServiceHost::AddService(grpc::Service* service, std::string readiness_name) {
  services_.emplace_back(service, std::move(readiness_name));
}

bool ServiceHost::Start(std::string* error) {
  // Both must be called before the builder is created: the health service is "not
  // thread safe" to enable later, and the reflection plugin registers itself globally.
  grpc::EnableDefaultHealthCheckService(true);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();

  SetComputeThreads(static_cast<unsigned>(options_.compute_threads));
  grpc::ServerBuilder builder;
  builder.AddListeningPort(options_.listen, grpc::InsecureServerCredentials(), &port_);
  // Clouds travel in 1 MiB chunks, but resumed maps and ground truth can be larger than
  // gRPC's 4 MiB default.
  builder.SetMaxReceiveMessageSize(options_.max_message_bytes);
  builder.SetMaxSendMessageSize(options_.max_message_bytes);
  // Bound the sync server's threads: past the quota new calls get RESOURCE_EXHAUSTED
  // instead of the process growing without limit. +2 for the pollers' accounting.
  grpc::ResourceQuota quota(program_ + "-quota");
  quota.SetMaxThreads(options_.max_threads + 2);
  builder.SetResourceQuota(quota);
  // Detect clients that vanished mid-stream (a killed episode runner) within a minute.
  builder.AddChannelArgument(GRPC_ARG_KEEPALIVE_TIME_MS, 60000);
  builder.AddChannelArgument(GRPC_ARG_KEEPALIVE_TIMEOUT_MS, 20000);
  std::vector<std::unique_ptr<grpc::experimental::ServerInterceptorFactoryInterface>> interceptors;
  interceptors.push_back(std::make_unique<RequestLogFactory>(in_flight_.get()));
  builder.experimental().SetInterceptorCreators(std::move(interceptors));
  for (auto& [service, name] : services_) builder.RegisterService(service);

  server_ = builder.BuildAndStart();
  if (!server_ || port_ == 0) {
    *error = "cannot listen on '" + options_.listen + "' (address in use, or not host:port?)";
    server_.reset();
    return false;
  }
  grpc::HealthCheckServiceInterface* health = server_->GetHealthCheckService();
  health->SetServingStatus("", true);
  for (auto& [service, name] : services_) health->SetServingStatus(name, true);

  const std::string host = options_.listen.substr(0, options_.listen.rfind(':'));
  SAVE_LOG(kInfo) << program_ << " serving on " << host << ":" << port_;
  if (!options_.port_file.empty()) {
    // Write then rename, so a reader polling for the file never sees it half-written.
    const std::string tmp = options_.port_file + ".tmp";
    std::ofstream(tmp) << port_ << "\n";
    std::rename(tmp.c_str(), options_.port_file.c_str());
  }
  return true;
}

void ServiceHost::Shutdown() {
  if (!server_ || shut_down_) return;
  shut_down_ = true;
  SAVE_LOG(kInfo) << program_ << " shutting down: health NOT_SERVING, draining for at most "
                  << options_.shutdown_grace_s << " s";
  server_->GetHealthCheckService()->Shutdown();
  // gRPC's own drain also waits for idle client connections to close, which a client
  // that keeps its channel open never does; so wait for our in-flight calls instead and
  // then shut down at once, cancelling whatever is still running at the deadline.
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::milliseconds(static_cast<int64_t>(options_.shutdown_grace_s * 1000));
  while (in_flight_->load() > 0 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (in_flight_->load() > 0) SAVE_LOG(kWarning) << program_ << " cancelling " << in_flight_->load() << " calls still running";
  server_->Shutdown(std::chrono::system_clock::now());
  server_->Wait();
  SAVE_LOG(kInfo) << program_ << " stopped";
}

int ServiceHost::ServeUntilSignal() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  int signal_number = 0;
  sigwait(&set, &signal_number);
  SAVE_LOG(kInfo) << program_ << " received " << (signal_number == SIGINT ? "SIGINT" : "SIGTERM");
  Shutdown();
  return 0;
}

}  // namespace save::rpc
