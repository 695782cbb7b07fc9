#include "common/rpc/call_pool.h"

#include <chrono>
#include <exception>

#include "common/log.h"

namespace save::rpc {

CallPool::CallPool(int workers, int max_queued) : max_queued_(static_cast<size_t>(std::max(1, max_queued))) {
  for (int i = 0; i < std::max(1, workers); ++i) threads_.emplace_back([this] { Loop(); });
}

CallPool::~CallPool() { Stop(); }

bool CallPool::Submit(std::function<void()> task) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stopping_ || queue_.size() >= max_queued_) return false;
    queue_.push_back(std::move(task));
  }
  ready_.notify_one();
  return true;
}

grpc::Status CallPool::BusyStatus() const {
  return grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED,
                      "the server is busy: " + std::to_string(max_queued_) +
                          " calls already wait for its workers (server.max_queued_calls); retry later");
}

size_t CallPool::queued() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return queue_.size();
}

bool CallPool::saturated() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return queue_.size() >= max_queued_;
}

void CallPool::Stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stopping_ && threads_.empty()) return;
    stopping_ = true;
  }
  ready_.notify_all();
  for (std::thread& t : threads_) {
    if (t.joinable()) t.join();
  }
  threads_.clear();
}

void CallPool::Loop() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    ready_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
    if (queue_.empty()) return;   // stopping, and nothing left to run
    std::function<void()> task = std::move(queue_.front());
    queue_.pop_front();
    lock.unlock();
    task();
    lock.lock();
  }
}

grpc::Status ClientGone(grpc::CallbackServerContext* context) {
  if (context->deadline() <= std::chrono::system_clock::now()) {
    return grpc::Status(grpc::StatusCode::DEADLINE_EXCEEDED, "the call's deadline passed before it could start");
  }
  if (context->IsCancelled()) return grpc::Status(grpc::StatusCode::CANCELLED, "cancelled by the client");
  return grpc::Status::OK;
}

grpc::Status Guarded(const std::function<grpc::Status()>& work) {
  const grpc::Status failed(grpc::StatusCode::INTERNAL, "the server could not complete the call (its log says why)");
  try {
    return work();
  } catch (const std::exception& e) {
    SAVE_LOG(kError) << "a call failed with an exception: " << e.what();
  } catch (...) {
    SAVE_LOG(kError) << "a call failed with an unknown exception";
  }
  return failed;
}

grpc::ServerUnaryReactor* RunUnary(CallPool* pool, grpc::CallbackServerContext* context,
                                   std::function<grpc::Status()> work) {
  grpc::ServerUnaryReactor* reactor = context->DefaultReactor();
  const bool queued = pool->Submit([reactor, context, work = std::move(work)] {
    grpc::Status status = ClientGone(context);
    if (status.ok()) status = Guarded(work);
    reactor->Finish(status);
  });
  if (!queued) reactor->Finish(pool->BusyStatus());
  return reactor;
}

}  // namespace save::rpc
