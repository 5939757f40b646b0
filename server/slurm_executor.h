// pendulard --executor slurm: every queued job becomes one Slurm job (`sbatch --parsable --requeue`
// of `pendular-run job`, named pendular-<job id>) whose files live in --slurm-work-dir/<job id>/,
// a directory the nodes share with the daemon: spec.json in, progress.pb and result.pb out.
//
// One thread submits and follows them. States come from Slurm itself (squeue --json, then
// scontrol show job -o for a job squeue no longer lists; never sacct, which needs accounting).
// The result file is ingested once: its checksum is checked and it is written to the store in
// one transaction that only a still-running job accepts. The Slurm job id is stored with the job,
// so a restarted daemon reattaches to its running jobs; a job claimed but not yet recorded is
// looked up by its name before it is submitted again, so none is submitted twice. A job Slurm
// requeues (node failure) stays one job here, its attempts counted from Slurm's restart count.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>

#include "pendular/v1/experiments.pb.h"
#include "pendular/v1/runner.pb.h"
#include "store.h"

namespace pendular::server {

// An sbatch --time value: minutes, MM:SS, HH:MM:SS, D-HH, D-HH:MM, D-HH:MM:SS, or UNLIMITED.
bool valid_slurm_time(const std::string& t);

struct SlurmOptions {
  std::string partition;          // empty: the cluster's default partition
  int cpus_per_job = 1;
  std::string time_limit = "60";  // sbatch --time, e.g. 60 (minutes) or 1-00:00:00
  std::string work_dir;           // shared with the nodes
  std::string runner;             // path of pendular-run as the nodes see it
  int poll_ms = 1000;
  int max_attempts = 3;           // Slurm restarts past this fail the job (scancel)
  // A spec's VTK records (outputs.vtk_interval): the node writes them into the job's work
  // directory, bounded as a local worker's; the daemon checks them and moves them into
  // DATA_DIR/vtk/JOB with their manifest (job_vtk_files.h) when it ingests the result.
  std::string data_dir;
  std::size_t max_vtk_records = 1000;
  std::uint64_t max_vtk_bytes = std::uint64_t{2048} << 20;
};

// What the executor tells the queue: live progress and the end of a job.
struct ExecutorHooks {
  std::function<void(const pendular::v1::JobProgress&)> publish;
  std::function<void(const std::string& id, const std::string& state)> publish_end;
};

class SlurmExecutor {
 public:
  SlurmExecutor(Store& store, SlurmOptions options, ExecutorHooks hooks);
  ~SlurmExecutor();
  SlurmExecutor(const SlurmExecutor&) = delete;
  SlurmExecutor& operator=(const SlurmExecutor&) = delete;

  // Reattaches to the jobs a previous daemon left with Slurm, then starts the thread.
  void start();
  // Stops following (the Slurm jobs run on; the next start reattaches).
  void stop();
  void request_stop();
  void wake();
  // scancel of a job this executor follows; false when it follows no such job.
  bool cancel(const std::string& id);

  // Checks the time limit's form, that the work directory is writable and the runner executable,
  // that Slurm answers (squeue) and has the partition asked for: empty when fine, else one line
  // saying what is wrong.
  static std::string preflight(const SlurmOptions& options);

 private:
  struct Track {
    std::string slurm_id;
    bool cancel_requested = false;
    long long progress_mtime_ns = 0;
    int attempts_seen = 0;
    std::chrono::steady_clock::time_point last_persist{};
  };
  struct SlurmState {
    std::string state;   // RUNNING, PENDING, COMPLETED, ...
    int restart_count = 0;
    std::string reason;
  };
  void loop();
  void reattach();
  void submit(const JobRow& job);
  void poll();
  void finish(const std::string& id, Track& t, const SlurmState& s);
  // Checks the VTK files a node wrote for `id` against its result file and moves them, with a
  // manifest, into DATA_DIR/vtk/ID. Throws VtkFilesLost naming a missing or damaged file.
  void take_in_vtk(const std::string& id, const pendular::v1::RunOutput& out);
  void read_progress(const std::string& id, Track& t);
  std::map<std::string, SlurmState> squeue_states(std::map<std::string, std::string>* by_name);
  std::optional<SlurmState> scontrol_state(const std::string& slurm_id);
  std::string job_dir(const std::string& id) const;
  void end(const std::string& id, JobState to, const std::string& error);

  Store& store_;
  const SlurmOptions opt_;
  ExecutorHooks hooks_;
  std::thread thread_;
  std::mutex mu_;
  std::condition_variable cv_;
  bool stopping_ = false;
  bool woken_ = false;
  std::map<std::string, Track> tracks_;  // our job id -> its Slurm job (thread-owned; cancels under mu_)
  std::set<std::string> cancels_;        // cancel requests not yet handled by the thread
};

}  // namespace pendular::server
