#include "job_command.h"

#include <google/protobuf/util/json_util.h>
#include <signal.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>

#include "experiment_spec.h"
#include "experiments/result_io.h"
#include "experiments/runner.h"
#include "experiments/vtk_recorder.h"
#include "run_convert.h"
#include "vtk_output.h"

namespace v1 = pendular::v1;
namespace ex = pendular::experiments;
namespace srv = pendular::server;

namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_term(int) { g_stop = true; }

// Progress to a file the daemon reads (whole files only, at most every second), and cancellation
// when Slurm sends SIGTERM.
class FileProgress final : public ex::Observer {
 public:
  FileProgress(std::string path, const std::string& id, const std::string& kind) : path_(std::move(path)), tracker_(id, kind) {}
  void on_progress(const ex::Progress& p) override {
    const v1::JobProgress out = tracker_.update(p);
    const auto now = std::chrono::steady_clock::now();
    if (path_.empty() || now - last_ < std::chrono::seconds(1)) return;
    last_ = now;
    try {
      srv::write_file_atomically(path_, out.SerializeAsString());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "warning: progress not written: %s\n", e.what());
    }
  }
  bool cancel_requested() override { return g_stop.load(); }

 private:
  std::string path_;
  srv::JobProgressTracker tracker_;
  std::chrono::steady_clock::time_point last_{};
};

int attempt_from_env() {
  const char* rc = std::getenv("SLURM_RESTART_COUNT");
  return rc ? std::atoi(rc) : 0;
}

void write_result(const JobArgs& a, v1::RunOutput out) {
  out.set_job_id(a.job_id);
  out.set_attempt(attempt_from_env());
  if (!a.result.empty()) srv::write_file_atomically(a.result, srv::encode_run_output(out));
}

}  // namespace

CLI::App* add_job_command(CLI::App& app, JobArgs& a) {
  CLI::App* c = app.add_subcommand(
      "job", "run a daemon job's spec file (what pendulard --executor slurm submits) and write its result file");
  c->add_option("--spec", a.spec, "spec as JSON (protobuf JSON mapping of pendular.v1.ExperimentSpec)")->required();
  c->add_option("--result", a.result, "result file to write (what pendulard ingests)");
  c->add_option("--progress", a.progress, "progress file to keep up to date (read for pendular watch)");
  c->add_option("--job-id", a.job_id, "the daemon's job id, recorded in the result file");
  c->add_option("--threads", a.threads, "OpenMP threads (default: the spec's)")->check(CLI::Range(1, 1024));
  c->add_option("--vtk", a.vtk_dir,
                 "write the spec's VTK records (outputs.vtk_interval) into DIR and list them, with sizes and CRC-32s, "
                 "in the result file (what pendulard --executor slurm asks for)");
  c->add_option("--vtk-max-records", a.vtk_max_records, "with --vtk: most records (0: no bound)");
  c->add_option("--vtk-max-bytes", a.vtk_max_bytes, "with --vtk: most bytes (0: no bound)");
  c->add_option("--out", a.out_dir, "also write DIR/result.json and DIR/<kind>.csv (the layout of pendular results)");
  return c;
}

int run_job_command(const JobArgs& a) {
  struct sigaction sa {};
  sa.sa_handler = on_term;
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGINT, &sa, nullptr);
  v1::RunOutput out;
  v1::ExperimentSpec spec;
  std::string text;
  try {
    text = srv::read_file(a.spec);
  } catch (const std::exception& e) {
    out.set_failure(std::string("--spec: ") + e.what());
    write_result(a, out);
    std::fprintf(stderr, "error: %s\n", out.failure().c_str());
    return 2;
  }
  if (auto st = google::protobuf::util::JsonStringToMessage(text, &spec); !st.ok()) {
    out.set_failure("--spec " + a.spec + " is not a valid spec: " + std::string(st.message()));
    write_result(a, out);
    std::fprintf(stderr, "error: %s\n", out.failure().c_str());
    return 2;
  }
  spec = srv::with_defaults(spec);
  if (a.threads > 0) spec.set_threads(a.threads);
  // The daemon's resource limits are its own policy: here only core's domains apply.
  srv::ExperimentLimits unlimited;
  unlimited.max_particles = std::numeric_limits<int>::max();
  unlimited.max_series_rows = std::numeric_limits<int>::max();
  unlimited.max_threads = 1024;
  unlimited.max_packing_bytes = std::numeric_limits<std::int64_t>::max();  // the daemon checked its own
  unlimited.max_vtk_records = std::numeric_limits<int>::max();             // --vtk-max-records bounds the run
  if (auto e = srv::validate(spec, unlimited)) {
    out.set_failure("spec." + e->message);
    write_result(a, out);
    std::fprintf(stderr, "error: %s\n", out.failure().c_str());
    return 2;
  }
  out.set_kind(srv::kind_of(spec));
  FileProgress progress(a.progress, a.job_id, out.kind());
  ex::RunResult r;
  std::unique_ptr<ex::VtkRecorder> vtk;
  try {
    ex::ExperimentSpec core = srv::to_core_spec(spec);
    if (!a.vtk_dir.empty() && srv::wants_vtk(spec))
      vtk = std::make_unique<ex::VtkRecorder>(progress,
                                              srv::vtk_output_of(spec, a.vtk_dir, a.vtk_max_records, a.vtk_max_bytes));
    r = ex::run_experiment(core, vtk ? static_cast<ex::Observer&>(*vtk) : progress);
    if (vtk && !r.cancelled && r.failure.empty())
      for (auto& f : srv::digest_files(a.vtk_dir, vtk->files())) *out.add_vtk_files() = std::move(f);
  } catch (const std::exception& e) {
    out.set_failure(e.what());
    write_result(a, out);
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  srv::to_proto(r, &out);
  write_result(a, out);
  if (!a.out_dir.empty()) ex::write_result_dir(a.out_dir, r);
  std::printf("%s\n", ex::result_json(r, false).c_str());
  if (r.cancelled) std::fprintf(stderr, "cancelled\n");
  if (!r.failure.empty()) std::fprintf(stderr, "error: %s\n", r.failure.c_str());
  return r.cancelled || !r.failure.empty() ? 1 : 0;
}
