#include "client/relay.h"

#include <algorithm>
#include <functional>

namespace save::client {

grpc::Status TakeCapture(v1::Simulator::Stub& sim, std::vector<v1::CaptureResponse>* messages,
                         std::chrono::milliseconds timeout) {
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + timeout);
  auto reader = sim.Capture(&context, v1::CaptureRequest());
  messages->clear();
  while (reader->Read(&messages->emplace_back())) {}   // read in place: a capture is megabytes
  messages->pop_back();
  return reader->Finish();
}

namespace {

/* Writes each chunk of `messages` as a request: swapped in, written, swapped back. */
grpc::Status WriteChunks(v1::Planner::Stub& planner, const std::string& session, const std::string& scan_id,
                         std::vector<v1::CaptureResponse>* messages, v1::IntegrateScanResponse* response,
                         grpc::ClientContext* context) {
  auto writer = planner.IntegrateScan(context, response);
  v1::IntegrateScanRequest request;
  request.set_session_id(session);
  request.set_scan_id(scan_id);
  for (v1::CaptureResponse& message : *messages) {
    request.mutable_chunk()->Swap(message.mutable_chunk());
    const bool written = writer->Write(request);   // serialised before it returns
    request.mutable_chunk()->Swap(message.mutable_chunk());
    if (!written) break;   // the server ended the call early: Finish says why
  }
  writer->WritesDone();
  return writer->Finish();
}

}  // namespace

grpc::Status IntegrateCapture(v1::Planner::Stub& planner, const std::string& session,
                              std::vector<v1::CaptureResponse>* messages, const std::string& scan_id,
                              v1::IntegrateScanResponse* response, const RetryPolicy& retry,
                              std::chrono::milliseconds timeout) {
  // Without a scan id a repeat could integrate the cloud twice: no retries then.
  const RetryPolicy policy = scan_id.empty() ? RetryPolicy{} : retry;
  return CallWithRetry(policy, timeout, [&](grpc::ClientContext* context) {
    response->Clear();
    return WriteChunks(planner, session, scan_id, messages, response, context);
  });
}

grpc::Status IntegrateCapture(v1::Planner::Stub& planner, const std::string& session,
                              const std::vector<v1::CaptureResponse>& messages, v1::IntegrateScanResponse* response,
                              std::chrono::milliseconds timeout) {
  std::vector<v1::CaptureResponse> copy = messages;
  return IntegrateCapture(planner, session, &copy, "", response, {}, timeout);
}

IntegrationQueue::IntegrationQueue(v1::Planner::Stub& planner, std::string session, RetryPolicy retry, size_t depth)
    : planner_(planner),
      session_(std::move(session)),
      retry_(retry),
      depth_(std::max<size_t>(depth, 1)),
      worker_([this] { Loop(); }) {}

IntegrationQueue::~IntegrationQueue() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    closing_ = true;
  }
  changed_.notify_all();
  worker_.join();
}

void IntegrationQueue::Push(std::vector<v1::CaptureResponse> capture, std::string scan_id) {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [&] { return waiting_.size() < depth_; });
  waiting_.emplace_back(std::move(capture), std::move(scan_id));
  changed_.notify_all();
}

grpc::Status IntegrationQueue::Drain() {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [&] { return waiting_.empty() && !busy_; });
  return first_error_;
}

void IntegrationQueue::Loop() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    changed_.wait(lock, [&] { return closing_ || !waiting_.empty(); });
    if (waiting_.empty()) return;   // closing, nothing left
    auto [capture, scan_id] = std::move(waiting_.front());
    waiting_.pop_front();
    busy_ = true;
    const bool failed = !first_error_.ok();
    changed_.notify_all();
    lock.unlock();
    grpc::Status status;
    if (!failed) {
      v1::IntegrateScanResponse response;
      status = IntegrateCapture(planner_, session_, &capture, scan_id, &response, retry_);
    }
    lock.lock();
    if (!status.ok() && first_error_.ok()) first_error_ = status;
    busy_ = false;
    changed_.notify_all();
  }
}

}  // namespace save::client
