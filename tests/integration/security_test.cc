// TLS, mutual TLS and bearer tokens on real servers, with a CA made by openssl at run
// time: who may call what, whose sessions are whose, and the refusal to serve other hosts
// without protection.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "client/channel.h"
#include "client/relay.h"
#include "client/server_process.h"
#include "run_cli.h"
#include "save/v1/planner.grpc.pb.h"
#include "save/v1/simulator.grpc.pb.h"
#include "tests/support/test_pki.h"

namespace save {
namespace {

using client::ClientSecurity;
using client::ServerProcess;
using testing::TestPki;

std::string TempPath(const std::string& name) {
  return std::string(::testing::TempDir()) + "/security_test_" + std::to_string(::getpid()) + "_" + name;
}

std::unique_ptr<grpc::ClientContext> Context() {
  auto c = std::make_unique<grpc::ClientContext>();
  c->set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(20));
  return c;
}

class SecurityTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    pki_ = new TestPki;
    ASSERT_TRUE(testing::MakeTestPki(TempPath("pki"), pki_)) << "openssl failed: see " << TempPath("pki") << "/openssl.log";
  }
  static void TearDownTestSuite() { delete pki_; }

  /* A planner serving TLS with tokens (and client certificates when `mutual`). */
  void StartPlanner(bool mutual = false) {
    std::vector<std::string> args = {"--tls-cert", pki_->server_cert, "--tls-key", pki_->server_key, "--tokens", pki_->tokens};
    if (mutual) args.insert(args.end(), {"--tls-client-ca", pki_->ca_cert});
    planner_ = std::make_unique<ServerProcess>(SAVE_PLANNER_BIN, args, TempPath(Name() + "_planner.log"));
    std::string error;
    ASSERT_TRUE(planner_->Start(std::chrono::seconds(30), &error)) << error;
  }
  static std::string Name() { return ::testing::UnitTest::GetInstance()->current_test_info()->name(); }

  ClientSecurity As(const std::string& who, bool certificate = false) {
    ClientSecurity s;
    s.tls_ca_file = pki_->ca_cert;
    if (!who.empty()) s.token_file = pki_->dir + "/" + who + ".token";
    if (certificate) {
      s.tls_cert_file = pki_->client_cert;
      s.tls_key_file = pki_->client_key;
    }
    std::string error;
    EXPECT_TRUE(s.Load(&error)) << error;
    return s;
  }
  std::unique_ptr<v1::Planner::Stub> Planner(const ClientSecurity& security) {
    return v1::Planner::NewStub(client::MakeChannel(planner_->address(), security));
  }

  static TestPki* pki_;
  std::unique_ptr<ServerProcess> planner_;
};
TestPki* SecurityTest::pki_ = nullptr;

TEST_F(SecurityTest, TlsAndATokenAreNeededForEveryCallButHealth) {
  StartPlanner();
  v1::CreateSessionRequest create;
  create.set_session_id("robot");
  v1::CreateSessionResponse created;
  EXPECT_TRUE(Planner(As("alice"))->CreateSession(Context().get(), create, &created).ok());

  v1::GetSessionStatsRequest stats;
  stats.set_session_id("robot");
  v1::SessionStats answer;
  grpc::Status status = Planner(As(""))->GetSessionStats(Context().get(), stats, &answer);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_NE(status.error_message().find("authorization: Bearer"), std::string::npos) << status.error_message();
  ClientSecurity forged = As("");
  forged.token = "not-a-token-of-this-server";
  status = Planner(forged)->GetSessionStats(Context().get(), stats, &answer);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::UNAUTHENTICATED);
  // A stream without a token is refused as a whole.
  v1::IntegrateScanResponse integrated;
  std::vector<v1::CaptureResponse> none(1);
  none[0].mutable_chunk()->set_frame_id("f");
  none[0].mutable_chunk()->set_num_chunks(1);
  none[0].mutable_chunk()->mutable_sensor_pose();
  EXPECT_EQ(client::IntegrateCapture(*Planner(As("")), "robot", none, &integrated).error_code(),
            grpc::StatusCode::UNAUTHENTICATED);
  // Plaintext does not get a connection at all.
  status = Planner({})->GetSessionStats(Context().get(), stats, &answer);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::UNAVAILABLE);
  // Health answers anyone who speaks TLS: probes carry no token.
  EXPECT_EQ(client::CheckHealth(*client::MakeChannel(planner_->address(), As("")), "save.v1.Planner",
                                std::chrono::seconds(5))
                .status,
            "SERVING");
  // `save` passes a token from a file.
  std::string out;
  EXPECT_EQ(testing::RunSave({"nbv", "--planner", planner_->address(), "--session", "robot", "--pose", "0,0,0",
                              "--tls-ca", pki_->ca_cert, "--token-file", pki_->dir + "/alice.token"},
                             &out),
            0)
      << out;
  EXPECT_EQ(testing::RunSave({"nbv", "--planner", planner_->address(), "--session", "robot", "--pose", "0,0,0",
                              "--tls-ca", pki_->ca_cert},
                             &out),
            1)
      << out;
  EXPECT_NE(out.find("UNAUTHENTICATED"), std::string::npos) << out;
}

TEST_F(SecurityTest, ASessionBelongsToThePrincipalThatCreatedIt) {
  StartPlanner();
  auto alice = Planner(As("alice"));
  auto bob = Planner(As("bob"));
  v1::CreateSessionRequest create;
  create.set_session_id("alices");
  v1::CreateSessionResponse created;
  ASSERT_TRUE(alice->CreateSession(Context().get(), create, &created).ok());

  const auto denied = [](const grpc::Status& s, const std::string& what) {
    EXPECT_EQ(s.error_code(), grpc::StatusCode::PERMISSION_DENIED) << what << ": " << s.error_message();
    EXPECT_NE(s.error_message().find("session 'alices' belongs to another principal"), std::string::npos) << what;
  };
  v1::GetSessionStatsRequest stats;
  stats.set_session_id("alices");
  v1::SessionStats stats_answer;
  denied(bob->GetSessionStats(Context().get(), stats, &stats_answer), "GetSessionStats");
  v1::ListObjectsRequest list;
  list.set_session_id("alices");
  v1::ListObjectsResponse objects;
  denied(bob->ListObjects(Context().get(), list, &objects), "ListObjects");
  v1::NextBestViewRequest nbv;
  nbv.set_session_id("alices");
  nbv.mutable_robot_pose();
  v1::NextBestViewResponse decision;
  denied(bob->NextBestView(Context().get(), nbv, &decision), "NextBestView");
  v1::ReportOutcomeRequest report;
  report.set_session_id("alices");
  report.set_decision_id(1);
  report.set_outcome(v1::OUTCOME_REACHED);
  v1::ReportOutcomeResponse ack;
  denied(bob->ReportOutcome(Context().get(), report, &ack), "ReportOutcome");
  v1::QueryVoxelsRequest query;
  query.set_session_id("alices");
  v1::QueryVoxelsResponse states;
  denied(bob->QueryVoxels(Context().get(), query, &states), "QueryVoxels");
  {
    v1::ExportMapRequest request;
    request.set_session_id("alices");
    request.set_format(v1::MAP_FORMAT_BT);
    auto context = Context();
    auto reader = bob->ExportMap(context.get(), request);
    v1::ExportMapChunk chunk;
    while (reader->Read(&chunk)) {}
    denied(reader->Finish(), "ExportMap");
  }
  {
    std::vector<v1::CaptureResponse> capture(1);
    v1::LabelledCloudChunk* chunk = capture[0].mutable_chunk();
    chunk->set_frame_id("f");
    chunk->set_num_chunks(1);
    chunk->mutable_sensor_pose()->mutable_position()->set_z(0.5);
    v1::IntegrateScanResponse integrated;
    denied(client::IntegrateCapture(*bob, "alices", capture, &integrated), "IntegrateScan");
  }
  v1::DeleteSessionRequest del;
  del.set_session_id("alices");
  v1::DeleteSessionResponse deleted;
  denied(bob->DeleteSession(Context().get(), del, &deleted), "DeleteSession");
  // Bob may not take the id either: it exists. Alice still has her session, and deletes it.
  EXPECT_EQ(bob->CreateSession(Context().get(), create, &created).error_code(), grpc::StatusCode::ALREADY_EXISTS);
  EXPECT_TRUE(alice->GetSessionStats(Context().get(), stats, &stats_answer).ok());
  EXPECT_TRUE(alice->DeleteSession(Context().get(), del, &deleted).ok());
}

TEST_F(SecurityTest, MutualTlsTurnsAwayClientsWithoutACertificate) {
  StartPlanner(/*mutual=*/true);
  v1::CreateSessionRequest create;
  v1::CreateSessionResponse created;
  EXPECT_EQ(Planner(As("alice"))->CreateSession(Context().get(), create, &created).error_code(),
            grpc::StatusCode::UNAVAILABLE);
  EXPECT_TRUE(Planner(As("alice", /*certificate=*/true))->CreateSession(Context().get(), create, &created).ok());
}

/* The exit code and output of a server started with `args` (it is stopped if it serves). */
int StartupOf(const std::string& binary, const std::vector<std::string>& args, std::string* out) {
  std::string command = "timeout 20 " + binary;
  for (const auto& a : args) command += " '" + a + "'";
  FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  char buffer[512];
  out->clear();
  while (std::fgets(buffer, sizeof(buffer), pipe)) *out += buffer;
  return WEXITSTATUS(::pclose(pipe));
}

TEST_F(SecurityTest, OtherHostsAreServedOnlyWithTlsAndTokensOrOnPurpose) {
  std::string out;
  for (const char* binary : {SAVE_PLANNER_BIN, SAVE_SIM_BIN}) {
    EXPECT_EQ(StartupOf(binary, {"--listen", "0.0.0.0:0"}, &out), 1) << out;
    EXPECT_NE(out.find("can be reached from other machines, but TLS and tokens are off"), std::string::npos) << out;
    EXPECT_NE(out.find("--allow-insecure"), std::string::npos) << out;
    EXPECT_EQ(StartupOf(binary, {"--listen", "0.0.0.0:0", "--tokens", pki_->tokens}, &out), 1) << out;
    EXPECT_NE(out.find("TLS is off"), std::string::npos) << out;
    EXPECT_EQ(StartupOf(binary, {"--listen", "0.0.0.0:0", "--tls-cert", pki_->server_cert}, &out), 1) << out;
    EXPECT_NE(out.find("needs both a certificate and its key"), std::string::npos) << out;
    EXPECT_EQ(StartupOf(binary, {"--listen", "127.0.0.1:0", "--tokens", "/nonexistent/tokens.yaml"}, &out), 1) << out;
    EXPECT_NE(out.find("the token file"), std::string::npos) << out;
  }
  // On purpose, or protected: it serves.
  for (const auto& args : std::vector<std::vector<std::string>>{
           {"--listen", "0.0.0.0:0", "--allow-insecure"},
           {"--listen", "0.0.0.0:0", "--tls-cert", pki_->server_cert, "--tls-key", pki_->server_key, "--tokens", pki_->tokens}}) {
    ServerProcess planner(SAVE_PLANNER_BIN, args, TempPath("open_planner.log"));
    std::string error;
    EXPECT_TRUE(planner.Start(std::chrono::seconds(30), &error)) << error;
    EXPECT_EQ(planner.Stop(), 0);
  }
}

/* A free loopback port, for a flag that needs one before the server starts. */
int FreePort() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t length = sizeof addr;
  if (fd < 0 || ::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0 ||
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &length) != 0) {
    ADD_FAILURE() << "no free port";
  }
  ::close(fd);
  return ntohs(addr.sin_port);
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/* The Kubernetes base's config files run as they are, their secret paths pointed at this
   test's CA and tokens: TLS and tokens on the API port, the health service alone and in
   plaintext on the health port, as the pods' gRPC probes need it. */
TEST_F(SecurityTest, TheDeployedConfigsServeTlsAndTokensWithHealthInPlaintextBeside) {
  for (const bool planner : {true, false}) {
    std::string config = ReadText(std::string(SAVE_SOURCE_DIR) + "/deploy/k8s/base/config/" +
                                  (planner ? "planner.yaml" : "sim.yaml"));
    ASSERT_FALSE(config.empty());
    const auto point = [&](const std::string& from, const std::string& to) {
      const size_t at = config.find(from);
      ASSERT_NE(at, std::string::npos) << from;
      config.replace(at, from.size(), to);
    };
    point("/etc/save/tls/tls.crt", pki_->server_cert);
    point("/etc/save/tls/tls.key", pki_->server_key);
    point("/etc/save/tokens/tokens.yaml", pki_->tokens);
    if (planner) point("/var/lib/save/sessions", TempPath("deployed_data"));
    const std::string path = TempPath(planner ? "planner.yaml" : "sim.yaml");
    std::ofstream(path) << config;
    const int health_port = FreePort();
    const std::string health = "127.0.0.1:" + std::to_string(health_port);
    std::vector<std::string> args = {"--config", path, "--health-listen", health};
    if (!planner) args.insert(args.end(), {"--worlds", SAVE_WORLDS_DIR});
    ServerProcess server(planner ? SAVE_PLANNER_BIN : SAVE_SIM_BIN, args, TempPath("deployed.log"));
    std::string error;
    ASSERT_TRUE(server.Start(std::chrono::seconds(30), &error)) << error;
    const std::string service = planner ? "save.v1.Planner" : "save.v1.Simulator";
    // The health port answers in plaintext, liveness and readiness, and offers nothing else.
    const auto plain = grpc::CreateChannel(health, grpc::InsecureChannelCredentials());
    EXPECT_EQ(client::CheckHealth(*plain, "", std::chrono::seconds(5)).status, "SERVING");
    EXPECT_EQ(client::CheckHealth(*plain, service, std::chrono::seconds(5)).status, "SERVING");
    v1::GetSessionStatsRequest stats;
    stats.set_session_id("robot");
    v1::SessionStats answer;
    v1::ListWorldsResponse worlds;
    const grpc::Status other = planner ? v1::Planner::NewStub(plain)->GetSessionStats(Context().get(), stats, &answer)
                                       : v1::Simulator::NewStub(plain)->ListWorlds(Context().get(), {}, &worlds);
    EXPECT_EQ(other.error_code(), grpc::StatusCode::UNIMPLEMENTED) << other.error_message();
    // `save health` against it, as the containers' HEALTHCHECK asks.
    std::string out;
    EXPECT_EQ(testing::RunSave({"health", "--planner", planner ? health : "", "--sim", planner ? "" : health}, &out), 0)
        << out;
    // The API port wants TLS and a token.
    EXPECT_EQ(client::CheckHealth(*client::MakeChannel(server.address(), As("alice")), service, std::chrono::seconds(5)).status,
              "SERVING");
    if (planner) {
      EXPECT_EQ(v1::Planner::NewStub(client::MakeChannel(server.address(), As("")))
                    ->GetSessionStats(Context().get(), stats, &answer)
                    .error_code(),
                grpc::StatusCode::UNAUTHENTICATED);
      v1::CreateSessionRequest create;
      create.set_session_id("robot");
      v1::CreateSessionResponse created;
      EXPECT_TRUE(v1::Planner::NewStub(client::MakeChannel(server.address(), As("alice")))
                      ->CreateSession(Context().get(), create, &created)
                      .ok());
    }
    EXPECT_EQ(server.Stop(), 0);
  }
  // An address in use stops the start, naming it: even when its owner let others share
  // it with SO_REUSEPORT, as another gRPC server does by default (a second planner would
  // otherwise take some of the first one's clients).
  const int busy = ::socket(AF_INET, SOCK_STREAM, 0);
  const int on = 1;
  ASSERT_EQ(::setsockopt(busy, SOL_SOCKET, SO_REUSEPORT, &on, sizeof on), 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t length = sizeof addr;
  ASSERT_EQ(::bind(busy, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
  ASSERT_EQ(::getsockname(busy, reinterpret_cast<sockaddr*>(&addr), &length), 0);
  ASSERT_EQ(::listen(busy, 4), 0);
  const std::string taken = "127.0.0.1:" + std::to_string(ntohs(addr.sin_port));
  std::string out;
  EXPECT_EQ(StartupOf(SAVE_PLANNER_BIN, {"--listen", "127.0.0.1:0", "--health-listen", taken}, &out), 1) << out;
  EXPECT_NE(out.find("--health-listen"), std::string::npos) << out;
  EXPECT_EQ(StartupOf(SAVE_PLANNER_BIN, {"--listen", taken}, &out), 1) << out;
  EXPECT_NE(out.find("cannot listen on '" + taken + "'"), std::string::npos) << out;
  ::close(busy);
}

TEST_F(SecurityTest, TheSimulatorTakesTokensToo) {
  ServerProcess sim(SAVE_SIM_BIN,
                    {"--tls-cert", pki_->server_cert, "--tls-key", pki_->server_key, "--tokens", pki_->tokens,
                     "--worlds", SAVE_WORLDS_DIR},
                    TempPath("sim.log"));
  std::string error;
  ASSERT_TRUE(sim.Start(std::chrono::seconds(30), &error)) << error;
  v1::ListWorldsResponse worlds;
  EXPECT_EQ(v1::Simulator::NewStub(client::MakeChannel(sim.address(), As("")))
                ->ListWorlds(Context().get(), v1::ListWorldsRequest(), &worlds)
                .error_code(),
            grpc::StatusCode::UNAUTHENTICATED);
  auto stub = v1::Simulator::NewStub(client::MakeChannel(sim.address(), As("bob")));
  ASSERT_TRUE(stub->ListWorlds(Context().get(), v1::ListWorldsRequest(), &worlds).ok());
  EXPECT_GT(worlds.worlds_size(), 0);
  std::vector<v1::CaptureResponse> capture;
  EXPECT_EQ(client::TakeCapture(*v1::Simulator::NewStub(client::MakeChannel(sim.address(), As(""))), &capture).error_code(),
            grpc::StatusCode::UNAUTHENTICATED);
}

}  // namespace
}  // namespace save
