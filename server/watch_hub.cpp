#include "watch_hub.h"

#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <vector>

#include "store_status.h"

namespace pendular::server {

namespace v1 = pendular::v1;
using Clock = std::chrono::steady_clock;

namespace {

// The store is looked at this often per stream: how a queued job's start, or
// an end, is seen; also the longest gap between two messages.
constexpr auto kStoreLook = std::chrono::seconds(1);
// How long the hub sleeps when nothing wakes it.
constexpr auto kTick = std::chrono::milliseconds(250);
// At most this many passes over the streams per second, however often jobs publish.
constexpr auto kMinPass = std::chrono::milliseconds(20);

bool terminal(JobState s) { return s == JobState::succeeded || s == JobState::failed || s == JobState::cancelled; }

// A call answered at once with an error.
class Rejected final : public grpc::ServerWriteReactor<v1::JobProgress> {
 public:
  explicit Rejected(const grpc::Status& s) { Finish(s); }
  void OnDone() override { delete this; }
};

}  // namespace

class WatchHub::Watcher final : public grpc::ServerWriteReactor<v1::JobProgress> {
 public:
  Watcher(WatchHub* hub, std::string id) : hub_(hub), id_(std::move(id)) {}

  void ref() { refs_.fetch_add(1); }
  void unref() {
    if (refs_.fetch_sub(1) == 1) delete this;
  }

  void OnWriteDone(bool ok) override {
    std::lock_guard<std::recursive_mutex> g(mu_);
    writing_ = false;
    if (!ok) {
      finish_locked(grpc::Status::OK);  // the watcher went away
    } else if (pending_finish_) {
      finish_locked(*pending_finish_);
    } else if (final_written_) {
      finish_locked(grpc::Status::OK);
    } else {
      hub_->wake();
    }
  }
  void OnCancel() override { end(grpc::Status::CANCELLED); }
  void OnDone() override {
    hub_->remove(this);
    unref();
  }

  // Ends the stream with `s` as soon as no write is in flight.
  void end(const grpc::Status& s) {
    std::lock_guard<std::recursive_mutex> g(mu_);
    if (writing_) {
      if (!pending_finish_) pending_finish_ = s;
      return;
    }
    finish_locked(s);
  }

  // Called from the hub thread: writes the next message when there is one.
  void poll(Store& store, JobQueue& queue, const std::string& data_dir) {
    std::lock_guard<std::recursive_mutex> g(mu_);
    if (finished_ || writing_ || pending_finish_) return;
    const auto now = Clock::now();
    v1::JobProgress p;
    std::uint64_t v = 0;
    const bool fresh = queue.wait_progress(id_, version_, 0, &p, &v);
    const bool live_ended = fresh && p.state() != "running" && !p.state().empty();
    const bool look = first_ || live_ended || now - last_look_ >= kStoreLook;
    if (!fresh && !look) return;
    if (look) {
      std::optional<JobRow> j;
      try {
        j = store.get_job(id_);
      } catch (const StoreError& e) {
        finish_locked(store_status(e, data_dir));
        return;
      } catch (const std::exception& e) {
        finish_locked({grpc::StatusCode::INTERNAL, std::string("WatchJob failed: ") + e.what()});
        return;
      }
      if (!j) {
        finish_locked({grpc::StatusCode::NOT_FOUND, "no job " + clip(id_) + " (see `pendular jobs`)"});
        return;
      }
      last_look_ = now;
      first_ = false;
      if (!fresh) {
        // The newest live progress when there is one (the last one, for a job that just ended,
        // or one whose updates come seldom, as a Slurm job's progress file): the store's copy
        // lags it and would run backwards. The store's view otherwise (queued, or before a restart).
        if (!((terminal(j->state) || j->state == JobState::running) && queue.wait_progress(id_, 0, 0, &p, &v))) {
          p.Clear();
          p.set_id(j->id);
          p.set_fraction(j->progress);
          p.set_eta_s(terminal(j->state) ? 0 : -1);
        }
      }
      p.set_state(to_string(j->state));
      final_written_ = terminal(j->state);
    } else {
      p.set_state("running");
    }
    if (fresh) version_ = v;
    out_ = p;
    writing_ = true;
    StartWrite(&out_);
  }

 private:
  void finish_locked(const grpc::Status& s) {
    if (finished_) return;
    finished_ = true;
    Finish(s);
  }

  WatchHub* hub_;
  const std::string id_;
  std::atomic<int> refs_{1};  // gRPC's, until OnDone; the hub takes one per pass
  std::recursive_mutex mu_;
  bool first_ = true, writing_ = false, finished_ = false, final_written_ = false;
  std::optional<grpc::Status> pending_finish_;
  std::uint64_t version_ = 0;
  Clock::time_point last_look_{};
  v1::JobProgress out_;  // alive while its write is in flight
};

WatchHub::WatchHub(Store& store, JobQueue& queue, int max_watchers, std::string data_dir)
    : store_(store), queue_(queue), max_watchers_(max_watchers), data_dir_(std::move(data_dir)) {
  thread_ = std::thread([this] { loop(); });
}

WatchHub::~WatchHub() { stop(); }

grpc::ServerWriteReactor<v1::JobProgress>* WatchHub::open(grpc::CallbackServerContext*,
                                                          const v1::WatchJobRequest* req) {
  if (req->id().empty()) return new Rejected({grpc::StatusCode::INVALID_ARGUMENT, "id must not be empty"});
  try {
    if (!store_.get_job(req->id()))
      return new Rejected({grpc::StatusCode::NOT_FOUND, "no job " + clip(req->id()) + " (see `pendular jobs`)"});
  } catch (const StoreError& e) {
    return new Rejected(store_status(e, data_dir_));
  } catch (const std::exception& e) {
    return new Rejected({grpc::StatusCode::INTERNAL, std::string("WatchJob failed: ") + e.what()});
  }
  std::lock_guard<std::mutex> g(mu_);
  if (stopping_) return new Rejected({grpc::StatusCode::UNAVAILABLE, "pendulard is stopping"});
  if (static_cast<int>(watchers_.size()) >= max_watchers_)
    return new Rejected({grpc::StatusCode::RESOURCE_EXHAUSTED,
                         std::to_string(watchers_.size()) + " WatchJob streams are open, this daemon's limit "
                         "(pendulard --max-watchers " + std::to_string(max_watchers_) +
                         "); close one, or poll with GetJob"});
  auto* w = new Watcher(this, req->id());
  watchers_.insert(w);
  woken_ = true;
  cv_.notify_one();
  return w;
}

void WatchHub::remove(Watcher* w) {
  std::lock_guard<std::mutex> g(mu_);
  watchers_.erase(w);
}

int WatchHub::open_streams() const {
  std::lock_guard<std::mutex> g(mu_);
  return static_cast<int>(watchers_.size());
}

void WatchHub::wake() {
  {
    std::lock_guard<std::mutex> g(mu_);
    woken_ = true;
  }
  cv_.notify_one();
}

void WatchHub::stop() {
  std::vector<Watcher*> open;
  {
    std::lock_guard<std::mutex> g(mu_);
    if (stopping_ && !thread_.joinable()) return;
    stopping_ = true;
    for (auto* w : watchers_) {
      w->ref();
      open.push_back(w);
    }
  }
  cv_.notify_one();
  for (auto* w : open) {
    w->end({grpc::StatusCode::UNAVAILABLE, "pendulard is stopping"});
    w->unref();
  }
  if (thread_.joinable()) thread_.join();
}

void WatchHub::loop() {
  auto last_pass = Clock::now();
  for (;;) {
    std::vector<Watcher*> batch;
    {
      std::unique_lock<std::mutex> lock(mu_);
      cv_.wait_for(lock, kTick, [&] { return stopping_ || woken_; });
      if (stopping_) return;
      woken_ = false;
      for (auto* w : watchers_) {
        w->ref();
        batch.push_back(w);
      }
    }
    for (auto* w : batch) {
      try {
        w->poll(store_, queue_, data_dir_);
      } catch (const std::exception& e) {
        spdlog::error("WatchJob: {}", e.what());
        w->end({grpc::StatusCode::INTERNAL, "WatchJob failed"});
      }
      w->unref();
    }
    const auto since = Clock::now() - last_pass;
    if (since < kMinPass) std::this_thread::sleep_for(kMinPass - since);
    last_pass = Clock::now();
  }
}

}  // namespace pendular::server
