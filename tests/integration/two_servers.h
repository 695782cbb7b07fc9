// A fixture with both real servers on free loopback ports, one pair per test (ctest runs
// tests in parallel), and their stubs.
#pragma once

#include <gtest/gtest.h>

#include "client/channel.h"
#include "client/relay.h"
#include "client/server_process.h"

namespace save::testing {

class TwoServersTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    const std::string dir = std::string(::testing::TempDir()) + "/" + ::testing::UnitTest::GetInstance()->current_test_suite()->name();
    planner_ = std::make_unique<client::ServerProcess>(SAVE_PLANNER_BIN, std::vector<std::string>{}, dir + "_" + name + "_planner.log");
    sim_ = std::make_unique<client::ServerProcess>(SAVE_SIM_BIN, std::vector<std::string>{"--worlds", SAVE_WORLDS_DIR},
                                                   dir + "_" + name + "_sim.log");
    std::string error;
    ASSERT_TRUE(planner_->Start(std::chrono::seconds(30), &error)) << error;
    ASSERT_TRUE(sim_->Start(std::chrono::seconds(30), &error)) << error;
    planner_stub_ = v1::Planner::NewStub(client::MakeChannel(planner_->address()));
    sim_stub_ = v1::Simulator::NewStub(client::MakeChannel(sim_->address()));
  }

  /* A context with a generous deadline, so a hung server fails the test instead of hanging it. */
  static std::unique_ptr<grpc::ClientContext> Context() {
    auto c = std::make_unique<grpc::ClientContext>();
    c->set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(60));
    return c;
  }

  /* The simulator loads `world` (a failed expectation if it cannot). */
  v1::LoadWorldResponse LoadWorld(const std::string& world) {
    v1::LoadWorldRequest request;
    request.set_world(world);
    v1::LoadWorldResponse response;
    EXPECT_TRUE(sim_stub_->LoadWorld(Context().get(), request, &response).ok());
    return response;
  }
  /* A planner session with the default settings. */
  void CreateSession(const std::string& id) {
    v1::CreateSessionRequest request;
    request.set_session_id(id);
    v1::CreateSessionResponse response;
    ASSERT_TRUE(planner_stub_->CreateSession(Context().get(), request, &response).ok());
  }

  std::unique_ptr<client::ServerProcess> planner_, sim_;
  std::unique_ptr<v1::Planner::Stub> planner_stub_;
  std::unique_ptr<v1::Simulator::Stub> sim_stub_;
};

}  // namespace save::testing
