// The worker pool behind ExperimentService. Jobs live in the store; workers
// claim them one at a time (highest priority, then oldest), run them through
// core/experiments exactly as pendular-run does, and write results in one
// transaction. Live progress is kept in memory for WatchJob.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "experiment_spec.h"
#include "slurm_executor.h"
#include "pendular/v1/experiments.pb.h"
#include "store.h"
#include "table_cache.h"

namespace pendular::server {

class JobQueue {
 public:
  // `tables` (optional, must outlive the queue): wet jobs take their scene bridge table from this
  // cache (memory, then the store, else built once and stored) instead of building their own.
  // `max_attempts`: a job found running at start-up after that many starts
  // (each ended by a crash) is failed instead of queued again. `data_dir`
  // names the directory in "disk full" errors.
  JobQueue(Store& store, int workers, TableCache* tables = nullptr, int max_attempts = 3, std::string data_dir = {});
  ~JobQueue();
  JobQueue(const JobQueue&) = delete;
  JobQueue& operator=(const JobQueue&) = delete;

  // Per-job bounds on VTK records (pendulard --max-vtk-records, --max-vtk-mb). Before start().
  void set_vtk_limits(std::size_t max_records, std::uint64_t max_bytes) {
    max_vtk_records_ = max_records;
    max_vtk_bytes_ = max_bytes;
  }

  // Whether triaxial jobs share prepared samples through the store (pendulard --no-sample-cache
  // turns it off). Jobs with VTK output never do: theirs must show the preparation. Before start().
  void set_sample_cache(bool on) { sample_cache_ = on; }

  // Runs jobs on Slurm instead of local worker threads (pendulard --executor slurm). Before start().
  void use_slurm(SlurmOptions options);
  bool uses_slurm() const { return slurm_ != nullptr; }

  // Puts jobs a dead daemon left running back in the queue (with Slurm: only those it ran
  // itself; Slurm's are reattached), then starts the workers or the Slurm executor.
  void start();
  // Stops the workers: running jobs are interrupted and go back to the queue,
  // so the next start runs them again from the beginning.
  void stop();
  // Tells running jobs to stop, without waiting (stop() then joins quickly).
  void request_stop();
  // Wakes a worker: new jobs were queued.
  void notify();
  // Asks the worker running `id` to stop it; false when no worker runs it.
  bool cancel_running(const std::string& id);

  // Latest progress of a job and a version counter that grows with each
  // update. Blocks until the version exceeds `seen` or `timeout_ms` passes;
  // returns false on time-out.
  bool wait_progress(const std::string& id, std::uint64_t seen, int timeout_ms, pendular::v1::JobProgress* out,
                     std::uint64_t* version);
  // Marks a job's live state ended (for watchers of jobs that end without running).
  void publish_end(const std::string& id, const std::string& state);
  // Called (from the publishing thread, without locks held) after each
  // progress update: the watch streams wake on it. Set before start().
  void set_progress_listener(std::function<void()> listener);

 private:
  struct Live {
    pendular::v1::JobProgress progress;
    std::uint64_t version = 0;
  };
  void worker_loop();
  void run_job(const JobRow& job);
  void publish(const pendular::v1::JobProgress& p);
  // Ends a job in the store; when the store cannot write (disk full) the end
  // is kept and retried before the next claim, so no job is left "running".
  void settle(const std::string& id, JobState to, const std::string& error);
  void settle_pending();

  Store& store_;
  const int workers_;
  TableCache* tables_;
  const int max_attempts_;
  const std::string data_dir_;
  std::size_t max_vtk_records_ = 1000;
  std::uint64_t max_vtk_bytes_ = std::uint64_t{2048} << 20;
  bool sample_cache_ = true;
  std::function<void()> listener_;
  std::vector<std::thread> threads_;
  std::mutex mu_;
  std::condition_variable wake_;
  std::condition_variable progress_cv_;
  bool stopping_ = false;
  // Bumped under mu_ by notify(): a worker that found nothing to claim sleeps until it changes (or
  // stop), so a submit or a stop that lands while it was claiming is never lost.
  std::uint64_t wake_generation_ = 0;
  std::set<std::string> cancel_;   // running jobs asked to stop
  std::set<std::string> running_;
  std::map<std::string, Live> live_;
  std::map<std::string, std::pair<JobState, std::string>> unsettled_;  // ends the store could not write yet
  std::unique_ptr<SlurmExecutor> slurm_;
};

}  // namespace pendular::server
