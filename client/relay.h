// Moving captures from the simulator (or a robot driver) into a planner session: the
// client relays them, the planner never talks to the simulator.
#pragma once

#include <chrono>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "client/channel.h"
#include "save/v1/planner.grpc.pb.h"
#include "save/v1/simulator.grpc.pb.h"

namespace save::client {

/* One Capture call: all its messages, in order. */
grpc::Status TakeCapture(v1::Simulator::Stub& sim, std::vector<v1::CaptureResponse>* messages,
                         std::chrono::milliseconds timeout = std::chrono::seconds(60));

/* Streams the chunks of one capture into `session` with IntegrateScan, tagged `scan_id`
   (empty: none). The chunks are swapped into each request and back once written, so
   `messages` is whole afterwards (a retry sends it again) and never copied. With a scan id
   and a retry policy, a planner that went away is called again until it is back; the
   scan id keeps a capture it had integrated already from being integrated twice. */
grpc::Status IntegrateCapture(v1::Planner::Stub& planner, const std::string& session,
                              std::vector<v1::CaptureResponse>* messages, const std::string& scan_id,
                              v1::IntegrateScanResponse* response, const RetryPolicy& retry = {},
                              std::chrono::milliseconds timeout = std::chrono::seconds(60));
/* The same from messages the caller keeps, without a scan id (tests). */
grpc::Status IntegrateCapture(v1::Planner::Stub& planner, const std::string& session,
                              const std::vector<v1::CaptureResponse>& messages, v1::IntegrateScanResponse* response,
                              std::chrono::milliseconds timeout = std::chrono::seconds(60));

/* Integrates captures into a session on a thread of its own, in the order pushed, so that
   the simulator renders the next capture of a motion while the planner integrates the
   last one. Push blocks while `depth` captures wait. The first failed IntegrateScan is
   kept and returned by Drain(); later captures are then dropped.

     IntegrationQueue queue(planner, "robot", retry);
     while (...) queue.Push(std::move(capture), "scan-7");
     grpc::Status s = queue.Drain();   // every pushed capture is in the map */
class IntegrationQueue {
 public:
  IntegrationQueue(v1::Planner::Stub& planner, std::string session, RetryPolicy retry = {}, size_t depth = 2);
  ~IntegrationQueue();
  IntegrationQueue(const IntegrationQueue&) = delete;
  IntegrationQueue& operator=(const IntegrationQueue&) = delete;

  void Push(std::vector<v1::CaptureResponse> capture, std::string scan_id = "");
  /* Waits until every pushed capture is integrated (or dropped after a failure). */
  grpc::Status Drain();

 private:
  void Loop();

  v1::Planner::Stub& planner_;
  const std::string session_;
  const RetryPolicy retry_;
  const size_t depth_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<std::pair<std::vector<v1::CaptureResponse>, std::string>> waiting_;   // capture, scan id
  bool busy_ = false, closing_ = false;
  grpc::Status first_error_;
  std::thread worker_;
};

}  // namespace save::client
