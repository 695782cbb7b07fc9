// CallPool: the threads that do the work of the servers' calls.
//
// Both servers serve gRPC's callback API. Its reactions (a chunk read, a write done, a new
// call) run on a few threads of the library that must never block, so a handler only checks
// its request there and hands the work — a decision, an integration, a capture — to this
// pool. No call holds a thread while it waits for its client: a stream that is slow or
// silent costs memory for its buffered chunks, not a worker.
//
// The pool has a fixed number of workers and a bounded queue. A call that finds the queue
// full is refused at once (Submit returns false; the services answer RESOURCE_EXHAUSTED),
// and saturated() tells ServiceHost to report the server NOT_SERVING on its readiness
// health until the queue has room again.
//
// Thread-safety: every method may be called from any thread.
//
//   CallPool pool(8, 256);
//   if (!pool.Submit([=] { reactor->Finish(Work()); })) reactor->Finish(Busy());
#pragma once

#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <grpcpp/grpcpp.h>

namespace save::rpc {

class CallPool {
 public:
  /* @param workers threads that run tasks (>= 1).
     @param max_queued tasks that may wait for a worker (>= 1). */
  CallPool(int workers, int max_queued);
  /* Stop(): queued tasks still run, then the workers are joined. */
  ~CallPool();
  CallPool(const CallPool&) = delete;
  CallPool& operator=(const CallPool&) = delete;

  /* Queues `task`; false (and `task` dropped) when the queue is full or the pool stopped. */
  bool Submit(std::function<void()> task);
  /* The status a call gets when Submit refused it. */
  grpc::Status BusyStatus() const;
  /* Tasks waiting for a worker, and whether that is the maximum. */
  size_t queued() const;
  bool saturated() const;
  int workers() const { return static_cast<int>(threads_.size()); }
  /* Refuses new tasks, lets the queued ones run and joins the workers. Idempotent. */
  void Stop();

 private:
  void Loop();

  const size_t max_queued_;
  mutable std::mutex mutex_;   // guards queue_ and stopping_
  std::condition_variable ready_;
  std::deque<std::function<void()>> queue_;
  bool stopping_ = false;
  std::vector<std::thread> threads_;
};

/* Runs `work` on `pool` and finishes the unary call with the status it returns. A call the
   pool refuses gets BusyStatus(); one whose client gave up while it waited for a worker
   gets CANCELLED or DEADLINE_EXCEEDED without running. Returns the reactor for the handler
   to return. `work` may fill the call's response. */
grpc::ServerUnaryReactor* RunUnary(CallPool* pool, grpc::CallbackServerContext* context,
                                   std::function<grpc::Status()> work);

/* work(), or INTERNAL when it throws (logged): the last line of defence of every unary
   call and stream producer. A handler validates first and maps its errors, but whatever
   escapes a library (a malformed file's exception, an allocation that fails) ends this
   call, not the server. */
grpc::Status Guarded(const std::function<grpc::Status()>& work);

/* The status of a call whose client is gone or out of time, or OK while it waits. */
grpc::Status ClientGone(grpc::CallbackServerContext* context);

}  // namespace save::rpc
