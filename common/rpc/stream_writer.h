// StreamWriter: the reactor of a server-streaming call that sends what a producer makes,
// batch by batch, without holding a thread or a lock while its client reads.
//
// The producer runs on the CallPool and fills a batch of messages (it may take the locks it
// needs and must release them before it returns); the reactor then writes them one at a
// time, each write completing when gRPC's flow control lets it, and asks the producer for
// the next batch once the last message of this one is on its way. A write the client does
// not take within the idle limit ends the call with DEADLINE_EXCEEDED; a client that goes
// away ends it with CANCELLED. Either way, and when the producer fails, `abandon` is called
// once, on the pool, so the service can undo what the stream had begun (a motion the
// simulator executes for it).
//
// States: producing (a task on the pool) or writing (one write outstanding), never both,
// until finished. Only the writing phase can be ended from outside (the idle timer, a
// failed write); once finished, no task is queued and no write started, so the reactor,
// which deletes itself when gRPC is done with the call, is never touched by a task after.
//
//   return StreamWriter<v1::ExportMapChunk>::Start(pool, dog, context, idle,
//       [=](auto* batch) { ...; batch->last = true; return grpc::Status::OK; });
#pragma once

#include <chrono>
#include <deque>
#include <functional>
#include <mutex>
#include <string>

#include <grpcpp/grpcpp.h>

#include "common/rpc/call_pool.h"
#include "common/rpc/watchdog.h"

namespace save::rpc {

/* The idle limit of streams, for messages: "30 s (server.stream_idle_timeout_s)". */
inline std::string IdleLimitText(std::chrono::milliseconds idle) {
  const double s = idle.count() / 1000.0;
  std::string text = std::to_string(s);
  text.erase(text.find_last_not_of('0') + 1);
  if (text.back() == '.') text.pop_back();
  return text + " s (server.stream_idle_timeout_s)";
}

template <typename Message>
class StreamWriter final : public grpc::ServerWriteReactor<Message> {
 public:
  struct Batch {
    std::deque<Message> messages;   // sent in order; may be empty only when last
    bool last = false;              // the call ends OK after these
  };
  using Produce = std::function<grpc::Status(Batch* batch)>;
  using Abandon = std::function<void(const grpc::Status& why)>;

  static grpc::ServerWriteReactor<Message>* Start(CallPool* pool, Watchdog* dog, grpc::CallbackServerContext* context,
                                                  std::chrono::milliseconds idle, Produce produce,
                                                  Abandon abandon = nullptr) {
    auto* writer = new StreamWriter(pool, dog, context, idle, std::move(produce), std::move(abandon));
    if (!pool->Submit([writer] { writer->RunProducer(); })) writer->End(pool->BusyStatus());
    return writer;
  }

  /* A stream refused before anything was produced (a missing token): no pool task. */
  static grpc::ServerWriteReactor<Message>* Refuse(const grpc::Status& status) {
    class Refusal final : public grpc::ServerWriteReactor<Message> {
     public:
      explicit Refusal(const grpc::Status& s) { this->Finish(s); }
      void OnDone() override { delete this; }
    };
    return new Refusal(status);
  }

  void OnWriteDone(bool ok) override {
    dog_->Disarm(timer_);
    if (finished()) return;   // the idle timer ended the call while this write was pending
    if (!ok) return End(grpc::Status(grpc::StatusCode::CANCELLED, "the client went away"));
    Next();
  }
  void OnDone() override {
    dog_->Disarm(timer_);
    delete this;
  }

 private:
  StreamWriter(CallPool* pool, Watchdog* dog, grpc::CallbackServerContext* context, std::chrono::milliseconds idle,
               Produce produce, Abandon abandon)
      : pool_(pool), dog_(dog), context_(context), idle_(idle), produce_(std::move(produce)), abandon_(std::move(abandon)) {}

  void RunProducer() {
    batch_ = Batch();
    grpc::Status status = ClientGone(context_);
    if (status.ok()) status = Guarded([this] { return produce_(&batch_); });
    if (!status.ok()) return End(status);
    Next();
  }

  /* The next message of the batch, the next batch, or the end. */
  void Next() {
    if (batch_.messages.empty()) {
      if (batch_.last) return End(grpc::Status::OK);
      if (finished()) return;
      if (!pool_->Submit([this] { RunProducer(); })) End(pool_->BusyStatus());
      return;
    }
    current_ = std::move(batch_.messages.front());
    batch_.messages.pop_front();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (finished_) return;
      timer_ = dog_->Arm(std::chrono::steady_clock::now() + idle_, [this] {
        End(grpc::Status(grpc::StatusCode::DEADLINE_EXCEEDED, "the client read nothing for " + IdleLimitText(idle_)));
      });
    }
    this->StartWrite(&current_);
  }

  bool finished() {
    std::lock_guard<std::mutex> lock(mutex_);
    return finished_;
  }

  /* Finishes the call once, whoever asks first; any status but a completed stream's
     abandons it. The abandon hook runs on the pool (it may wait for a lock a long call
     holds, which the watchdog's thread must not), or here when the pool is full. */
  void End(const grpc::Status& status) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (finished_) return;
      finished_ = true;
    }
    const bool completed = status.ok() && batch_.last && batch_.messages.empty();
    if (!completed && abandon_) {
      Abandon hook = abandon_;
      if (!pool_->Submit([hook, status] { hook(status); })) hook(status);
    }
    this->Finish(status);
  }

  CallPool* const pool_;
  Watchdog* const dog_;
  grpc::CallbackServerContext* const context_;
  const std::chrono::milliseconds idle_;
  const Produce produce_;
  const Abandon abandon_;
  Batch batch_;          // the producing or writing phase owns it; they never overlap
  Message current_;      // the message being written
  Watchdog::Id timer_ = 0;
  std::mutex mutex_;     // guards finished_ (and orders the timer's arming against End)
  bool finished_ = false;
};

}  // namespace save::rpc
