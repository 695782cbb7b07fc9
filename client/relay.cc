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

/* Writes each chunk of `messages` as a request; `take` moves a chunk in (the messages
   are then spent) or copies it. */
grpc::Status WriteChunks(v1::Planner::Stub& planner, const std::string& session, size_t count,
                         const std::function<void(size_t, v1::LabelledCloudChunk*)>& take,
                         v1::IntegrateScanResponse* response, std::chrono::milliseconds timeout) {
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + timeout);
  auto writer = planner.IntegrateScan(&context, response);
  v1::IntegrateScanRequest request;
  request.set_session_id(session);
  for (size_t i = 0; i < count; ++i) {
    take(i, request.mutable_chunk());
    if (!writer->Write(request)) break;   // the server ended the call early: Finish says why
  }
  writer->WritesDone();
  return writer->Finish();
}

}  // namespace

grpc::Status IntegrateCapture(v1::Planner::Stub& planner, const std::string& session,
                              const std::vector<v1::CaptureResponse>& messages, v1::IntegrateScanResponse* response,
                              std::chrono::milliseconds timeout) {
  return WriteChunks(
      planner, session, messages.size(), [&](size_t i, v1::LabelledCloudChunk* chunk) { *chunk = messages[i].chunk(); },
      response, timeout);
}

grpc::Status IntegrateCapture(v1::Planner::Stub& planner, const std::string& session,
                              std::vector<v1::CaptureResponse>&& messages, v1::IntegrateScanResponse* response,
                              std::chrono::milliseconds timeout) {
  return WriteChunks(
      planner, session, messages.size(),
      [&](size_t i, v1::LabelledCloudChunk* chunk) { chunk->Swap(messages[i].mutable_chunk()); }, response, timeout);
}

IntegrationQueue::IntegrationQueue(v1::Planner::Stub& planner, std::string session, size_t depth)
    : planner_(planner), session_(std::move(session)), depth_(std::max<size_t>(depth, 1)), worker_([this] { Loop(); }) {}

IntegrationQueue::~IntegrationQueue() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    closing_ = true;
  }
  changed_.notify_all();
  worker_.join();
}

void IntegrationQueue::Push(std::vector<v1::CaptureResponse> capture) {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [&] { return waiting_.size() < depth_; });
  waiting_.push_back(std::move(capture));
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
    std::vector<v1::CaptureResponse> capture = std::move(waiting_.front());
    waiting_.pop_front();
    busy_ = true;
    const bool failed = !first_error_.ok();
    changed_.notify_all();
    lock.unlock();
    grpc::Status status;
    if (!failed) {
      v1::IntegrateScanResponse response;
      status = IntegrateCapture(planner_, session_, std::move(capture), &response);
    }
    lock.lock();
    if (!status.ok() && first_error_.ok()) first_error_ = status;
    busy_ = false;
    changed_.notify_all();
  }
}

}  // namespace save::client
