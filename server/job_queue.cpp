#include "job_queue.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <functional>

#include "experiments/observer.h"
#include "experiments/vtk_recorder.h"
#include "job_vtk_files.h"
#include "run_convert.h"
#include "sample_store_cache.h"
#include "vtk_output.h"

namespace pendular::server {

namespace v1 = pendular::v1;
namespace ex = pendular::experiments;

namespace {

// The store hears about progress at most this often; watchers hear every update.
constexpr auto kPersistInterval = std::chrono::seconds(2);

}  // namespace

// Bridges core's observer to the queue: progress out, cancellation in.
class JobObserver final : public ex::Observer {
 public:
  JobObserver(Store& store, std::string id, const std::string& kind, std::function<bool()> should_stop,
              std::function<void(const v1::JobProgress&)> publish)
      : store_(store), id_(std::move(id)), tracker_(id_, kind), should_stop_(std::move(should_stop)),
        publish_(std::move(publish)) {}

  void on_progress(const ex::Progress& p) override {
    const v1::JobProgress out = tracker_.update(p);
    const double f = out.fraction();
    publish_(out);
    const auto now = std::chrono::steady_clock::now();
    if (now - last_persist_ >= kPersistInterval) {
      last_persist_ = now;
      // Best effort: a full disk must not stop the run (watchers still hear
      // every update); the store gets the next one that fits.
      try {
        store_.set_progress(id_, f);
      } catch (const std::exception& e) {
        spdlog::warn("job {}: progress not stored: {}", id_, e.what());
      }
    }
  }
  bool cancel_requested() override { return should_stop_(); }

 private:
  Store& store_;
  std::string id_;
  JobProgressTracker tracker_;
  std::function<bool()> should_stop_;
  std::function<void(const v1::JobProgress&)> publish_;
  std::chrono::steady_clock::time_point last_persist_ = std::chrono::steady_clock::now();
};

JobQueue::JobQueue(Store& store, int workers, TableCache* tables, int max_attempts, std::string data_dir)
    : store_(store), workers_(workers), tables_(tables), max_attempts_(max_attempts), data_dir_(std::move(data_dir)) {}

void JobQueue::set_progress_listener(std::function<void()> listener) { listener_ = std::move(listener); }

void JobQueue::settle(const std::string& id, JobState to, const std::string& error) {
  try {
    store_.end_job(id, to, error);
    return;
  } catch (const std::exception& e) {
    spdlog::error("job {}: its end ({}) cannot be stored yet: {}; retrying", id, to_string(to), e.what());
  }
  std::lock_guard<std::mutex> g(mu_);
  unsettled_[id] = {to, error};
}

void JobQueue::settle_pending() {
  std::map<std::string, std::pair<JobState, std::string>> todo;
  {
    std::lock_guard<std::mutex> g(mu_);
    todo.swap(unsettled_);
  }
  for (auto& [id, end] : todo) {
    try {
      store_.end_job(id, end.first, end.second);
      spdlog::info("job {}: its end ({}) is stored now", id, to_string(end.first));
    } catch (const std::exception&) {
      std::lock_guard<std::mutex> g(mu_);
      unsettled_.emplace(id, end);
    }
  }
}

JobQueue::~JobQueue() { stop(); }

void JobQueue::use_slurm(SlurmOptions options) {
  options.max_attempts = max_attempts_;
  slurm_ = std::make_unique<SlurmExecutor>(
      store_, std::move(options),
      ExecutorHooks{[this](const v1::JobProgress& p) { publish(p); },
                    [this](const std::string& id, const std::string& state) { publish_end(id, state); }});
}

void JobQueue::start() {
  int failed = 0;
  if (int n = store_.requeue_running_jobs(max_attempts_, &failed, slurm_ ? "local" : ""); n > 0)
    spdlog::warn("{} job(s) were running when the previous daemon stopped; they are queued again", n);
  if (failed > 0)
    spdlog::error("{} job(s) were running during each of their last {} daemon crashes; they are failed, not "
                  "retried (pendulard --max-attempts)", failed, max_attempts_);
  if (slurm_) {
    slurm_->start();
    return;
  }
  for (int i = 0; i < workers_; ++i) threads_.emplace_back([this] { worker_loop(); });
}

void JobQueue::stop() {
  request_stop();
  if (slurm_) slurm_->stop();
  for (auto& t : threads_) t.join();
  threads_.clear();
}

void JobQueue::request_stop() {
  {
    std::lock_guard<std::mutex> g(mu_);
    stopping_ = true;
  }
  wake_.notify_all();
  progress_cv_.notify_all();
  if (slurm_) slurm_->request_stop();
}

void JobQueue::notify() {
  if (slurm_) slurm_->wake();
  {
    std::lock_guard<std::mutex> g(mu_);
    ++wake_generation_;
  }
  wake_.notify_all();  // every idle worker looks: a campaign queues many jobs at once
}

bool JobQueue::cancel_running(const std::string& id) {
  if (slurm_) return slurm_->cancel(id);
  std::lock_guard<std::mutex> g(mu_);
  if (!running_.count(id)) return false;
  cancel_.insert(id);
  return true;
}

void JobQueue::publish(const v1::JobProgress& p) {
  {
    std::lock_guard<std::mutex> g(mu_);
    auto& l = live_[p.id()];
    l.progress = p;
    ++l.version;
  }
  progress_cv_.notify_all();
  if (listener_) listener_();
}

void JobQueue::publish_end(const std::string& id, const std::string& state) {
  v1::JobProgress p;
  {
    std::lock_guard<std::mutex> g(mu_);
    auto it = live_.find(id);
    if (it != live_.end()) p = it->second.progress;
  }
  p.set_id(id);
  p.set_state(state);
  if (state == "succeeded") p.set_fraction(1);
  p.set_eta_s(0);
  publish(p);
}

bool JobQueue::wait_progress(const std::string& id, std::uint64_t seen, int timeout_ms, v1::JobProgress* out,
                             std::uint64_t* version) {
  std::unique_lock<std::mutex> lock(mu_);
  const bool got = progress_cv_.wait_for(lock, std::chrono::milliseconds(timeout_ms), [&] {
    auto it = live_.find(id);
    return stopping_ || (it != live_.end() && it->second.version > seen);
  });
  auto it = live_.find(id);
  if (!got || it == live_.end() || it->second.version <= seen) return false;
  *out = it->second.progress;
  *version = it->second.version;
  return true;
}

void JobQueue::worker_loop() {
  for (;;) {
    std::optional<JobRow> job;
    {
      std::unique_lock<std::mutex> lock(mu_);
      for (;;) {
        if (stopping_) return;
        const std::uint64_t generation = wake_generation_;
        const bool pending = !unsettled_.empty();
        lock.unlock();
        bool store_failed = false;
        try {
          if (pending) settle_pending();
          job = store_.claim_next_job();
        } catch (const StoreError& e) {
          store_failed = true;
          if (e.fault() == StoreFault::corrupt && !e.job_id().empty()) {
            spdlog::error("job {} is damaged in the store and cannot run: {}", e.job_id(), e.what());
            settle(e.job_id(), JobState::failed, "the stored job is damaged and cannot run");
          } else {
            spdlog::error("workers cannot claim jobs: {}{}", e.what(),
                          e.fault() == StoreFault::full ? " (disk full: " + data_dir_ + ")" : "");
          }
        } catch (const std::exception& e) {
          store_failed = true;
          spdlog::error("workers cannot claim jobs: {}", e.what());
        }
        lock.lock();
        if (store_failed) {
          // Try again in a second (or at a submit or stop), serving on meanwhile.
          wake_.wait_for(lock, std::chrono::seconds(1), [&] { return stopping_; });
          continue;
        }
        if (job) {
          running_.insert(job->id);
          break;
        }
        // Nothing queued: sleep until a submit or a stop (also one that came while claiming), with a
        // periodic look in case another process queued work in the same store.
        wake_.wait_for(lock, std::chrono::seconds(5),
                       [&] { return stopping_ || wake_generation_ != generation; });
      }
    }
    try {
      run_job(*job);
    } catch (const std::exception& e) {
      // run_job handles its own faults; this is the last line before std::terminate.
      spdlog::error("job {}: {}", job->id, e.what());
      settle(job->id, JobState::failed, std::string("internal error: ") + e.what());
      publish_end(job->id, "failed");
    }
    std::lock_guard<std::mutex> g(mu_);
    running_.erase(job->id);
    cancel_.erase(job->id);
  }
}

void JobQueue::run_job(const JobRow& job) {
  spdlog::info("job {} ({}) started, attempt {}", job.id, job.kind, job.attempts);
  v1::ExperimentSpec spec;
  if (!spec.ParseFromString(job.spec)) {
    settle(job.id, JobState::failed, "stored spec cannot be read");
    publish_end(job.id, "failed");
    return;
  }
  bool shutdown_hit = false;
  auto should_stop = [&] {
    std::lock_guard<std::mutex> g(mu_);
    shutdown_hit = stopping_;
    return stopping_ || cancel_.count(job.id) > 0;
  };
  JobObserver obs(store_, job.id, job.kind, should_stop,
                  [this](const v1::JobProgress& p) { publish(p); });
  // Wet jobs: the scene table from the daemon's cache (one build per (r, u*) domain, reused).
  ex::TableProvider provider;
  if (tables_)
    provider = [this, id = job.id](const tables::TableSpec& ts) {
      CachedTable c = tables_->get_or_build(ts);
      spdlog::info("job {}: bridge table {} ({})", id, c.id, to_string(c.source));
      return c.table;
    };
  // VTK records (outputs.vtk_interval): written into DATA_DIR/vtk/JOB (a previous attempt's
  // files go first), kept with their manifest only when the job succeeds.
  const std::string vtk_dir = wants_vtk(spec) ? job_vtk_dir(data_dir_, job.id) : std::string();
  std::unique_ptr<ex::VtkRecorder> vtk;
  // Triaxial jobs of one sample share its preparation (core/experiments/prepared_sample.h); a run
  // from a stored sample writes no preparation records, so VTK jobs prepare their own.
  StoreSampleCache samples(store_, job.id, data_dir_);
  ex::SampleCache* cache = sample_cache_ && vtk_dir.empty() ? &samples : nullptr;
  v1::RunOutput out;
  try {
    if (!vtk_dir.empty()) {
      remove_vtk_files(vtk_dir);
      vtk = std::make_unique<ex::VtkRecorder>(obs, vtk_output_of(spec, vtk_dir, max_vtk_records_, max_vtk_bytes_));
    }
    out = run_spec(spec, vtk ? static_cast<ex::Observer&>(*vtk) : obs, provider, cache);
    if (!out.cancelled() && !out.failure().empty()) throw std::runtime_error(out.failure());
    if (vtk && !out.cancelled()) keep_vtk_files(vtk_dir, job.id, vtk->files());
  } catch (const std::exception& e) {
    const std::string why = vtk_write_failure(e, data_dir_);
    spdlog::warn("job {} failed: {}", job.id, why);
    if (!vtk_dir.empty()) remove_vtk_files(vtk_dir);
    settle(job.id, JobState::failed, why);
    publish_end(job.id, "failed");
    return;
  }
  if (!vtk_dir.empty() && out.cancelled()) remove_vtk_files(vtk_dir);
  const bool cancelled = out.cancelled();
  if (cancelled) {
    if (shutdown_hit) {
      // Interrupted by a daemon stop, not by a user: run it again next start.
      settle(job.id, JobState::queued, "");
      spdlog::info("job {} interrupted by shutdown; queued again", job.id);
    } else {
      settle(job.id, JobState::cancelled, "cancelled by request");
      publish_end(job.id, "cancelled");
      spdlog::info("job {} cancelled", job.id);
    }
    return;
  }
  std::vector<std::string> series;
  series.reserve(static_cast<std::size_t>(out.series_size()));
  for (const auto& row : out.series()) series.push_back(row.SerializeAsString());
  bool stored = false;
  try {
    stored = store_.complete_job(job.id, out.summary().SerializeAsString(), series);
  } catch (const StoreError& e) {
    // The transaction rolled back whole: nothing of this job's results, and
    // nothing stored before, was touched. The job fails and says why.
    const std::string why = e.fault() == StoreFault::full
                                ? "disk full: " + data_dir_ + ": its results (" + std::to_string(series.size()) +
                                      " rows) could not be stored; submit it again when there is room"
                                : std::string("its results could not be stored: ") + e.what();
    spdlog::error("job {}: {}", job.id, why);
    if (!vtk_dir.empty()) remove_vtk_files(vtk_dir);
    settle(job.id, JobState::failed, why);
    publish_end(job.id, "failed");
    return;
  }
  if (!stored && !vtk_dir.empty()) remove_vtk_files(vtk_dir);
  if (stored) {
    spdlog::info("job {} succeeded: {} rows, {:.1f} s{}", job.id, series.size(), out.summary().wall_s(),
                 vtk ? ", " + std::to_string(vtk->records().size()) + " VTK records" : std::string());
    publish_end(job.id, "succeeded");
  }
}

}  // namespace pendular::server
