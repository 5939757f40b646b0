#include "job_queue.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <functional>

#include "experiments/isotropic.h"
#include "experiments/observer.h"
#include "experiments/swcc.h"
#include "format.h"
#include "experiments/triaxial.h"

namespace pendular::server {

namespace v1 = pendular::v1;
namespace ex = pendular::experiments;

namespace {

// The wet columns of a series row from a protocol record (TriaxialRecord, SwccRecord).
template <class Record>
void set_wet_columns(v1::SeriesRow& row, const Record& rec) {
  row.set_saturation(rec.saturation);
  row.set_menisci(static_cast<std::int64_t>(rec.menisci));
  row.set_p_cap_pa(rec.p_cap_pa);
  row.set_q_cap_pa(rec.q_cap_pa);
  row.set_p_chi_pa(rec.p_chi_pa);
  row.set_p_gamma_pa(rec.p_gamma_pa);
  row.set_p_cap_forces_pa(rec.p_cap_forces_pa);
}

// Share of a triaxial job's wall time spent preparing the sample: a rough
// split, used only to turn phase fractions into one job fraction for ETAs.
constexpr double kPreparationShare = 0.3;
// The store hears about progress at most this often; watchers hear every update.
constexpr auto kPersistInterval = std::chrono::seconds(2);

}  // namespace

// Bridges core's observer to the queue: progress out, cancellation in.
class JobObserver final : public ex::Observer {
 public:
  JobObserver(Store& store, std::string id, bool triaxial, std::function<bool()> should_stop,
              std::function<void(const v1::JobProgress&)> publish)
      : store_(store), id_(std::move(id)), triaxial_(triaxial), should_stop_(std::move(should_stop)),
        publish_(std::move(publish)) {}

  void on_progress(const ex::Progress& p) override {
    double f = p.fraction;
    if (triaxial_) f = p.phase == "loading" ? kPreparationShare + (1 - kPreparationShare) * p.fraction
                                             : kPreparationShare * p.fraction;
    f = std::clamp(f, last_fraction_, 1.0);  // never runs backwards
    last_fraction_ = f;
    v1::JobProgress out;
    out.set_id(id_);
    out.set_state("running");
    out.set_phase(std::string(p.phase));
    out.set_step(p.step);
    out.set_fraction(f);
    out.set_strain(p.strain);
    out.set_p_pa(p.p_pa);
    out.set_q_pa(p.q_pa);
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
    out.set_eta_s(f > 0.01 ? elapsed * (1 - f) / f : -1);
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
  bool triaxial_;
  std::function<bool()> should_stop_;
  std::function<void(const v1::JobProgress&)> publish_;
  double last_fraction_ = 0;
  std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point last_persist_ = t0_;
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

void JobQueue::start() {
  int failed = 0;
  if (int n = store_.requeue_running_jobs(max_attempts_, &failed); n > 0)
    spdlog::warn("{} job(s) were running when the previous daemon stopped; they are queued again", n);
  if (failed > 0)
    spdlog::error("{} job(s) were running during each of their last {} daemon crashes; they are failed, not "
                  "retried (pendulard --max-attempts)", failed, max_attempts_);
  for (int i = 0; i < workers_; ++i) threads_.emplace_back([this] { worker_loop(); });
}

void JobQueue::stop() {
  request_stop();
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
}

void JobQueue::notify() {
  {
    std::lock_guard<std::mutex> g(mu_);
    ++wake_generation_;
  }
  wake_.notify_all();  // every idle worker looks: a campaign queues many jobs at once
}

bool JobQueue::cancel_running(const std::string& id) {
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
  JobObserver obs(store_, job.id, job.kind == "triaxial", should_stop,
                  [this](const v1::JobProgress& p) { publish(p); });
  // Wet jobs: the scene table from the daemon's cache (one build per (r, u*) domain, reused).
  ex::TableProvider provider;
  if (tables_)
    provider = [this, id = job.id](const tables::TableSpec& ts) {
      CachedTable c = tables_->get_or_build(ts);
      spdlog::info("job {}: bridge table {} ({})", id, c.id, to_string(c.source));
      return c.table;
    };
  v1::ResultSummary summary;
  std::vector<std::string> series;
  bool cancelled = false;
  try {
    if (job.kind == "triaxial") {
      ex::TriaxialSpec ts = to_triaxial(spec);
      ts.fluid.table_provider = provider;
      ts.preparation.fluid.table_provider = provider;
      auto r = ex::run_triaxial(ts, obs);
      cancelled = r.cancelled;
      summary.set_particles(spec.scene().particles());
      summary.set_porosity_initial(r.porosity_initial);
      summary.set_peak_q_pa(r.summary.peak_q_pa);
      summary.set_peak_p_pa(r.summary.peak_p_pa);
      summary.set_phi_peak_deg(r.summary.phi_peak_deg);
      summary.set_residual_q_pa(r.summary.residual_q_pa);
      summary.set_steps(r.steps);
      summary.set_wall_s(r.wall_s);
      summary.set_particle_steps_per_s(r.particle_steps_per_s);
      summary.set_contacts_per_particle(r.contacts_per_particle);
      summary.set_porosity(r.preparation.porosity);
      summary.set_p_pa(r.preparation.p_pa);
      summary.set_coordination(r.contacts_per_particle);
      summary.set_saturation(r.wet_initial.saturation);  // at the start of loading, as in Table 2
      summary.set_eta_cont_peak(r.summary.eta_cont_peak);
      summary.set_p_cont_at_peak_pa(r.summary.p_cont_at_peak_pa);
      summary.set_q_cont_at_peak_pa(r.summary.q_cont_at_peak_pa);
      for (const auto& rec : r.records) {
        v1::SeriesRow row;
        row.set_step(rec.step);
        row.set_axial_strain(rec.axial_strain);
        row.set_volumetric_strain(rec.volumetric_strain);
        row.set_p_pa(rec.p_pa);
        row.set_q_pa(rec.q_pa);
        row.set_porosity(rec.porosity);
        row.set_coordination(rec.coordination);
        row.set_sigma_axial_pa(rec.sigma_axial_pa);
        row.set_sigma_lateral_pa(0.5 * (rec.sigma_lateral_x_pa + rec.sigma_lateral_y_pa));
        row.set_p_cont_pa(rec.p_cont_pa);
        row.set_q_cont_pa(rec.q_cont_pa);
        set_wet_columns(row, rec);
        series.push_back(row.SerializeAsString());
      }
    } else if (job.kind == "isotropic") {
      ex::IsotropicSpec is = to_isotropic(spec);
      is.fluid.table_provider = provider;
      auto r = ex::run_isotropic(is, obs);
      cancelled = r.cancelled;
      summary.set_particles(spec.scene().particles());
      summary.set_porosity(r.porosity);
      summary.set_porosity_initial(r.porosity);
      summary.set_p_pa(r.p_pa);
      summary.set_coordination(r.coordination);
      summary.set_contacts_per_particle(r.coordination);
      summary.set_saturation(r.wet.saturation);
      summary.set_steps(r.steps);
      summary.set_wall_s(r.wall_s);
      if (r.wall_s > 0) summary.set_particle_steps_per_s(static_cast<double>(r.steps) * spec.scene().particles() / r.wall_s);
      if (!r.converged && !r.cancelled) throw std::runtime_error("isotropic compaction did not converge");
    } else if (job.kind == "swcc") {
      ex::SwccSpec ws = to_swcc(spec);
      ws.fluid.table_provider = provider;
      auto r = ex::run_swcc(ws, obs);
      cancelled = r.cancelled;
      summary.set_particles(spec.scene().particles());
      summary.set_porosity_initial(r.preparation.porosity);  // the dry prepared sample
      summary.set_contacts_per_particle(r.preparation.coordination);
      if (!r.records.empty()) {  // the state at the path's last suction
        const auto& last = r.records.back();
        summary.set_porosity(last.porosity);
        summary.set_p_pa(last.p_pa);
        summary.set_coordination(last.coordination);
        summary.set_saturation(last.saturation);
      }
      summary.set_steps(r.steps);
      summary.set_wall_s(r.wall_s);
      if (r.wall_s > 0) summary.set_particle_steps_per_s(static_cast<double>(r.steps) * spec.scene().particles() / r.wall_s);
      std::int64_t step = r.preparation.steps;
      std::string unconverged;
      for (const auto& rec : r.records) {
        step += rec.steps;
        v1::SeriesRow row;
        row.set_step(step);
        row.set_suction_pa(rec.suction_pa);
        set_wet_columns(row, rec);
        row.set_porosity(rec.porosity);
        row.set_coordination(rec.coordination);
        row.set_p_pa(rec.p_pa);
        row.set_q_pa(rec.q_pa);
        row.set_overlapping_menisci_fraction(rec.overlapping_menisci_fraction);
        series.push_back(row.SerializeAsString());
        if (!rec.converged) unconverged += (unconverged.empty() ? "" : ", ") + format_number(rec.suction_pa) + " Pa";
      }
      if (!cancelled && !r.preparation.converged) throw std::runtime_error("swcc: the dry compaction did not converge");
      if (!cancelled && !unconverged.empty())
        throw std::runtime_error("swcc: the stress servo did not converge at suction " + unconverged);
    } else {
      throw std::runtime_error("unknown job kind '" + job.kind + "'");
    }
  } catch (const std::exception& e) {
    spdlog::warn("job {} failed: {}", job.id, e.what());
    settle(job.id, JobState::failed, e.what());
    publish_end(job.id, "failed");
    return;
  }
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
  bool stored = false;
  try {
    stored = store_.complete_job(job.id, summary.SerializeAsString(), series);
  } catch (const StoreError& e) {
    // The transaction rolled back whole: nothing of this job's results, and
    // nothing stored before, was touched. The job fails and says why.
    const std::string why = e.fault() == StoreFault::full
                                ? "disk full: " + data_dir_ + ": its results (" + std::to_string(series.size()) +
                                      " rows) could not be stored; submit it again when there is room"
                                : std::string("its results could not be stored: ") + e.what();
    spdlog::error("job {}: {}", job.id, why);
    settle(job.id, JobState::failed, why);
    publish_end(job.id, "failed");
    return;
  }
  if (stored) {
    spdlog::info("job {} succeeded: {} rows, {:.1f} s", job.id, series.size(), summary.wall_s());
    publish_end(job.id, "succeeded");
  }
}

}  // namespace pendular::server
