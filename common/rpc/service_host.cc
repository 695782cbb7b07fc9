#include "common/rpc/service_host.h"
#include "common/rpc/status_name.h"

#include <pthread.h>
#include <signal.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <thread>

#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/health_check_service_interface.h>
#include <grpcpp/support/server_interceptor.h>

#include "common/log.h"
#include "common/net_address.h"
#include "common/parallel.h"

namespace save::rpc {
namespace {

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
      line << "rpc " << method_ << " " << StatusCodeName(status.error_code()) << " " << ms << "ms";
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
  RequireMap(file, server, "server");
  if (server["max_threads"]) {
    throw YamlError(Where(file, server["max_threads"]) +
                    ": 'max_threads' is gone: calls no longer hold a thread each; set 'workers' (threads that do "
                    "the calls' work) and 'max_queued_calls' instead");
  }
  CheckKeys(file, server,
            {"listen", "workers", "max_queued_calls", "stream_idle_timeout_s", "max_message_mib", "shutdown_grace_s",
             "compute_threads", "tls_cert", "tls_key", "tls_client_ca", "tokens", "allow_insecure", "health_listen"},
            "server");
  const auto read_int = [&](const char* key, int64_t lo, int64_t hi, int* target) {
    const int64_t v = ReadInt(file, server, key, *target);
    if (v < lo || v > hi) {
      throw YamlError(Where(file, server[key]) + ": '" + key + "': must be in [" + std::to_string(lo) + ", " +
                      std::to_string(hi) + "]");
    }
    *target = static_cast<int>(v);
  };
  const auto read_seconds = [&](const char* key, double lo, double hi, double* target) {
    *target = ReadDouble(file, server, key, *target);
    if (*target < lo || *target > hi) {
      throw YamlError(Where(file, server[key]) + ": '" + key + "': must be in [" + std::to_string(lo) + ", " +
                      std::to_string(hi) + "]");
    }
  };
  options->listen = ReadString(file, server, "listen", options->listen);
  options->health_listen = ReadString(file, server, "health_listen", options->health_listen);
  read_int("workers", 1, 256, &options->workers);
  read_int("max_queued_calls", 1, 100000, &options->max_queued_calls);
  int mib = options->max_message_bytes >> 20;
  read_int("max_message_mib", 4, 1024, &mib);
  options->max_message_bytes = mib << 20;
  read_int("compute_threads", 0, 64, &options->compute_threads);
  read_seconds("shutdown_grace_s", 0, 600, &options->shutdown_grace_s);
  read_seconds("stream_idle_timeout_s", 0.1, 3600, &options->stream_idle_timeout_s);
  options->tls_cert_file = ReadString(file, server, "tls_cert", options->tls_cert_file);
  options->tls_key_file = ReadString(file, server, "tls_key", options->tls_key_file);
  options->tls_client_ca_file = ReadString(file, server, "tls_client_ca", options->tls_client_ca_file);
  options->tokens_file = ReadString(file, server, "tokens", options->tokens_file);
  options->allow_insecure = ReadBool(file, server, "allow_insecure", options->allow_insecure);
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

}  // namespace

ServiceHost::ServiceHost(ServerOptions options, std::string program)
    : options_(std::move(options)),
      program_(std::move(program)),
      pool_(std::make_unique<CallPool>(options_.workers, options_.max_queued_calls)),
      watchdog_(std::make_unique<Watchdog>()) {
  if (!options_.tokens_file.empty()) {
    try {
      tokens_ = TokenTable::Load(options_.tokens_file);
    } catch (const YamlError& e) {
      setup_error_ = std::string("the token file: ") + e.what();
    }
  }
  context_.pool = pool_.get();
  context_.watchdog = watchdog_.get();
  context_.stream_idle = std::chrono::milliseconds(static_cast<int64_t>(options_.stream_idle_timeout_s * 1000));
  context_.tokens = &tokens_;
}

ServiceHost::~ServiceHost() { Shutdown(); }

void ServiceHost::AddService(grpc::Service* service, std::string readiness_name) {
  services_.emplace_back(service, std::move(readiness_name));
}

bool ServiceHost::Start(std::string* error) {
  if (!setup_error_.empty()) {
    *error = setup_error_;
    return false;
  }
  const bool tls = !options_.tls_cert_file.empty() || !options_.tls_key_file.empty();
  if (tls && (options_.tls_cert_file.empty() || options_.tls_key_file.empty())) {
    *error = "TLS needs both a certificate and its key (--tls-cert and --tls-key)";
    return false;
  }
  if (!options_.tls_client_ca_file.empty() && !tls) {
    *error = "a client CA (--tls-client-ca) needs TLS: give --tls-cert and --tls-key too";
    return false;
  }
  if (!IsLoopbackAddress(options_.listen) && !(tls && tokens_.enabled()) && !options_.allow_insecure) {
    *error = "'" + options_.listen + "' can be reached from other machines, but " +
             (tls ? "no tokens are set (--tokens)" : tokens_.enabled() ? "TLS is off (--tls-cert, --tls-key)"
                                                                      : "TLS and tokens are off") +
             ": anyone there could read and change every session. Configure them (docs/security.md), or pass "
             "--allow-insecure to serve it this way on purpose";
    return false;
  }
  std::shared_ptr<grpc::ServerCredentials> credentials = grpc::InsecureServerCredentials();
  if (tls) {
    grpc::SslServerCredentialsOptions ssl;
    grpc::SslServerCredentialsOptions::PemKeyCertPair pair;
    if (!ReadFile(options_.tls_key_file, "TLS key", &pair.private_key, error) ||
        !ReadFile(options_.tls_cert_file, "TLS certificate", &pair.cert_chain, error)) {
      return false;
    }
    ssl.pem_key_cert_pairs.push_back(pair);
    if (!options_.tls_client_ca_file.empty()) {
      if (!ReadFile(options_.tls_client_ca_file, "client CA", &ssl.pem_root_certs, error)) return false;
      // Mutual TLS: a client without a certificate the CA signed does not get a connection.
      ssl.client_certificate_request = GRPC_SSL_REQUEST_AND_REQUIRE_CLIENT_CERTIFICATE_AND_VERIFY;
    }
    credentials = grpc::SslServerCredentials(ssl);
  }

  // Both must be called before the builder is created: the health service is "not
  // thread safe" to enable later, and the reflection plugin registers itself globally.
  // Reflection cannot ask for a token, so a server that requires them does not offer it.
  grpc::EnableDefaultHealthCheckService(true);
  if (!tokens_.enabled()) grpc::reflection::InitProtoReflectionServerBuilderPlugin();

  SetComputeThreads(static_cast<unsigned>(options_.compute_threads));
  grpc::ServerBuilder builder;
  builder.AddListeningPort(options_.listen, credentials, &port_);
  // gRPC binds with SO_REUSEPORT by default: a second server on a port in use would start
  // and take half of its connections. A port in use is an error instead.
  builder.AddChannelArgument(GRPC_ARG_ALLOW_REUSEPORT, 0);
  // Clouds travel in 1 MiB chunks, but resumed maps and ground truth can be larger than
  // gRPC's 4 MiB default.
  builder.SetMaxReceiveMessageSize(options_.max_message_bytes);
  builder.SetMaxSendMessageSize(options_.max_message_bytes);
  // The services use the callback API and hold no thread per call; only reflection is a
  // sync service. Its threads stay bounded (+2 for the pollers' accounting).
  grpc::ResourceQuota quota(program_ + "-quota");
  quota.SetMaxThreads(4 + 2);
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
  if (!options_.health_listen.empty()) {
    // The same health answers on a port of their own, in plaintext and with nothing else
    // on it: Kubernetes' gRPC probes and container HEALTHCHECKs speak neither TLS nor
    // tokens. One grpc::Server offers all its services on all its ports, hence a second.
    grpc::ServerBuilder health_builder;
    health_builder.AddListeningPort(options_.health_listen, grpc::InsecureServerCredentials(), &health_port_);
    health_builder.AddChannelArgument(GRPC_ARG_ALLOW_REUSEPORT, 0);
    grpc::ResourceQuota health_quota(program_ + "-health-quota");
    health_quota.SetMaxThreads(2 + 2);
    health_builder.SetResourceQuota(health_quota);
    health_server_ = health_builder.BuildAndStart();
    if (!health_server_ || health_port_ == 0) {
      *error = "cannot listen on '" + options_.health_listen + "' (--health-listen: address in use, or not host:port?)";
      health_server_.reset();
      server_->Shutdown(std::chrono::system_clock::now());
      server_->Wait();
      server_.reset();
      return false;
    }
  }
  SetHealth("", true);
  for (auto& [service, name] : services_) SetHealth(name, true);
  ready_ = true;
  load_timer_ = watchdog_->Arm(std::chrono::steady_clock::now() + std::chrono::milliseconds(50), [this] { WatchLoad(); });

  const std::string host = options_.listen.substr(0, options_.listen.rfind(':'));
  SAVE_LOG(kInfo) << program_ << " serving on " << host << ":" << port_ << (tls ? " with TLS" : "")
                  << (options_.tls_client_ca_file.empty() ? "" : " (client certificates required)")
                  << (tokens_.enabled() ? ", " + std::to_string(tokens_.size()) + " token(s)" : "") << ", "
                  << pool_->workers() << " workers"
                  << (health_server_ ? ", health also on " + options_.health_listen.substr(0, options_.health_listen.rfind(':')) +
                                           ":" + std::to_string(health_port_)
                                     : "");
  if (!options_.port_file.empty()) {
    // Write then rename, so a reader polling for the file never sees it half-written.
    const std::string tmp = options_.port_file + ".tmp";
    std::ofstream(tmp) << port_ << "\n";
    std::rename(tmp.c_str(), options_.port_file.c_str());
  }
  return true;
}

void ServiceHost::SetHealth(const std::string& name, bool serving) {
  server_->GetHealthCheckService()->SetServingStatus(name, serving);
  if (health_server_) health_server_->GetHealthCheckService()->SetServingStatus(name, serving);
}

void ServiceHost::WatchLoad() {
  // Runs on the watchdog's thread every 50 ms while serving: readiness follows whether
  // the call pool can take another call.
  if (shutting_down_.load()) return;
  const bool ready = !pool_->saturated();
  if (ready != ready_.load()) {
    ready_ = ready;
    for (auto& [service, name] : services_) SetHealth(name, ready);
    if (ready) {
      SAVE_LOG(kInfo) << program_ << " takes calls again: readiness SERVING";
    } else {
      SAVE_LOG(kWarning) << program_ << " cannot take calls (" << options_.max_queued_calls
                         << " wait for its workers): readiness NOT_SERVING";
    }
  }
  load_timer_ = watchdog_->Arm(std::chrono::steady_clock::now() + std::chrono::milliseconds(50), [this] { WatchLoad(); });
}

void ServiceHost::Shutdown() {
  if (!server_ || shut_down_) return;
  shut_down_ = true;
  // Stop the load watch first: it must not turn readiness back on.
  shutting_down_ = true;
  watchdog_->Disarm(load_timer_.load());
  watchdog_->Disarm(load_timer_.load());   // a re-arm made while the first was running
  SAVE_LOG(kInfo) << program_ << " shutting down: health NOT_SERVING, draining for at most "
                  << options_.shutdown_grace_s << " s";
  server_->GetHealthCheckService()->Shutdown();
  if (health_server_) health_server_->GetHealthCheckService()->Shutdown();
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
  if (health_server_) {
    health_server_->Shutdown(std::chrono::system_clock::now());
    health_server_->Wait();
  }
  pool_->Stop();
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
  // The drain waits for calls to notice their cancellation; one that does not (stuck in a
  // library) must not keep the process alive past its orchestrator's patience.
  const double limit_s = options_.shutdown_grace_s + 1.0;
  std::thread([limit_s, program = program_] {
    std::this_thread::sleep_for(std::chrono::milliseconds(static_cast<int64_t>(limit_s * 1000)));
    SAVE_LOG(kError) << program << " did not finish shutting down within " << limit_s << " s; exiting now";
    ExitProcess(1);
  }).detach();
  Shutdown();
  return 0;
}

}  // namespace save::rpc
