#include "slurm_executor.h"

#include <google/protobuf/util/json_util.h>
#include <spdlog/spdlog.h>
#include <sys/stat.h>

#include <chrono>
#include <filesystem>
#include <sstream>
#include <nlohmann/json.hpp>

#include "job_vtk_files.h"
#include "run_convert.h"
#include "vtk_output.h"
#include "subprocess.h"

namespace pendular::server {

namespace fs = std::filesystem;
namespace v1 = pendular::v1;

namespace {

constexpr double kCommandTimeoutS = 30;
// At start a Slurm that does not answer soon is a set-up fault, said at once.
constexpr double kPreflightTimeoutS = 10;
constexpr auto kPersistInterval = std::chrono::seconds(2);

std::string job_name(const std::string& id) { return "pendular-" + id; }

// Single-quoted for sh: every ' becomes '\''.
std::string sh_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string first_line(const std::string& text) {
  std::string s = text.substr(0, text.find('\n'));
  return s.size() > 300 ? s.substr(0, 300) : s;
}

// Slurm states after which the job will not run again by itself.
bool terminal(const std::string& state) {
  return state == "COMPLETED" || state == "FAILED" || state == "CANCELLED" || state == "TIMEOUT" ||
         state == "NODE_FAIL" || state == "OUT_OF_MEMORY" || state == "BOOT_FAIL" || state == "DEADLINE" ||
         state == "PREEMPTED" || state == "SPECIAL_EXIT";
}

// squeue --json names a state as a string (22.05) or as a list of flags (23.02 on).
std::string state_of(const nlohmann::json& j) {
  const auto& s = j.value("job_state", nlohmann::json());
  if (s.is_string()) return s.get<std::string>();
  if (s.is_array() && !s.empty() && s.front().is_string()) return s.front().get<std::string>();
  return "";
}

std::string id_text(const nlohmann::json& v) {
  if (v.is_number_integer()) return std::to_string(v.get<long long>());
  if (v.is_string()) return v.get<std::string>();
  if (v.is_object() && v.contains("number")) return id_text(v["number"]);
  return "";
}

long long mtime_ns(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return 0;
  return static_cast<long long>(st.st_mtim.tv_sec) * 1000000000LL + st.st_mtim.tv_nsec;
}

}  // namespace

bool valid_slurm_time(const std::string& t) {
  if (t == "UNLIMITED" || t == "INFINITE") return true;
  // [D-]numbers separated by ':' (at most three), D and each number all digits.
  std::string rest = t;
  if (const auto dash = t.find('-'); dash != std::string::npos) {
    const std::string d = t.substr(0, dash);
    if (d.empty() || d.find_first_not_of("0123456789") != std::string::npos) return false;
    rest = t.substr(dash + 1);
  }
  int parts = 0;
  std::size_t start = 0;
  for (;;) {
    const auto colon = rest.find(':', start);
    const std::string part = rest.substr(start, colon == std::string::npos ? std::string::npos : colon - start);
    if (part.empty() || part.size() > 6 || part.find_first_not_of("0123456789") != std::string::npos) return false;
    ++parts;
    if (colon == std::string::npos) break;
    start = colon + 1;
  }
  return parts <= 3;  // 0 is sbatch's "no limit"
}

SlurmExecutor::SlurmExecutor(Store& store, SlurmOptions options, ExecutorHooks hooks)
    : store_(store), opt_(std::move(options)), hooks_(std::move(hooks)) {}

SlurmExecutor::~SlurmExecutor() { stop(); }

std::string SlurmExecutor::preflight(const SlurmOptions& o) {
  std::error_code ec;
  fs::create_directories(o.work_dir, ec);
  if (ec) return "--slurm-work-dir " + o.work_dir + " cannot be created: " + ec.message();
  const std::string probe = (fs::path(o.work_dir) / ".pendulard-probe").string();
  try {
    write_file_atomically(probe, "ok");
    fs::remove(probe, ec);
  } catch (const std::exception& e) {
    return "--slurm-work-dir " + o.work_dir + " is not writable: " + e.what();
  }
  if (::access(o.runner.c_str(), X_OK) != 0)
    return "--slurm-runner " + o.runner + " is not an executable pendular-run";
  if (!valid_slurm_time(o.time_limit))
    return "--slurm-time must be an sbatch time limit (minutes, MM:SS, HH:MM:SS, D-HH, D-HH:MM, D-HH:MM:SS or "
           "UNLIMITED), got '" + o.time_limit + "'";
  const CommandResult r = run_command({"squeue", "--json"}, kPreflightTimeoutS);
  if (r.exit_code != 0)
    return "Slurm does not answer (squeue --json: " +
           (r.timed_out ? "no answer within " + std::to_string(static_cast<int>(kPreflightTimeoutS)) + " s"
                        : first_line(r.err.empty() ? (r.exit_code == 127 ? "not installed" : r.out) : r.err)) +
           "); check SLURM_CONF and the controller, or use --executor local";
  if (!o.partition.empty()) {
    const CommandResult p = run_command({"sinfo", "-h", "-o", "%R"}, kPreflightTimeoutS);
    std::string names, line;
    std::istringstream lines(p.out);
    bool found = false;
    while (std::getline(lines, line)) {
      if (line == o.partition) found = true;
      names += (names.empty() ? "" : ", ") + line;
    }
    if (p.exit_code == 0 && !found)
      return "--slurm-partition " + o.partition + " is not a partition of this cluster (sinfo lists: " + names + ")";
  }
  return "";
}

void SlurmExecutor::start() {
  reattach();
  thread_ = std::thread([this] { loop(); });
}

void SlurmExecutor::request_stop() {
  {
    std::lock_guard<std::mutex> g(mu_);
    stopping_ = true;
  }
  cv_.notify_all();
}

void SlurmExecutor::stop() {
  request_stop();
  if (thread_.joinable()) thread_.join();
}

void SlurmExecutor::wake() {
  {
    std::lock_guard<std::mutex> g(mu_);
    woken_ = true;
  }
  cv_.notify_all();
}

bool SlurmExecutor::cancel(const std::string& id) {
  {
    std::lock_guard<std::mutex> g(mu_);
    cancels_.insert(id);
    woken_ = true;
  }
  cv_.notify_all();
  return true;
}

std::string SlurmExecutor::job_dir(const std::string& id) const { return (fs::path(opt_.work_dir) / id).string(); }

void SlurmExecutor::end(const std::string& id, JobState to, const std::string& error) {
  try {
    if (store_.end_job(id, to, error)) hooks_.publish_end(id, to_string(to));
  } catch (const std::exception& e) {
    spdlog::error("job {}: its end ({}) cannot be stored yet: {}; retrying at the next poll", id, to_string(to),
                  e.what());
    return;
  }
  tracks_.erase(id);
}

void SlurmExecutor::reattach() {
  JobFilter f;
  f.state = JobState::running;
  f.executor = "slurm";
  f.limit = 1000000;
  std::vector<JobRow> running;
  try {
    running = store_.list_jobs(f);
  } catch (const std::exception& e) {
    spdlog::error("slurm: cannot list running jobs to reattach: {}", e.what());
    return;
  }
  std::map<std::string, std::string> by_name;
  if (!running.empty()) squeue_states(&by_name);
  for (const auto& j : running) {
    std::string sid = j.slurm_job_id;
    if (sid.empty()) {
      // Claimed, maybe submitted, but the id never reached the store: look for it by name.
      auto it = by_name.find(job_name(j.id));
      if (it != by_name.end()) {
        sid = it->second;
        store_.set_slurm_job_id(j.id, sid);
        spdlog::info("job {}: found Slurm job {} by name; reattached", j.id, sid);
      } else {
        spdlog::info("job {}: claimed but never submitted to Slurm; submitting it now", j.id);
        submit(j);
        continue;
      }
    } else {
      spdlog::info("job {}: reattached to Slurm job {}", j.id, sid);
    }
    Track t;
    t.slurm_id = sid;
    t.attempts_seen = j.attempts;
    tracks_[j.id] = t;
  }
}

void SlurmExecutor::submit(const JobRow& job) {
  const std::string dir = job_dir(job.id);
  try {
    fs::create_directories(dir);
    // A new run starts clean: nothing of an earlier one may be taken for its result.
    fs::remove(fs::path(dir) / "result.pb");
    fs::remove(fs::path(dir) / "progress.pb");
    v1::ExperimentSpec spec;
    if (!spec.ParseFromString(job.spec)) throw std::runtime_error("stored spec cannot be read");
    std::string json;
    google::protobuf::util::JsonPrintOptions o;
    o.preserve_proto_field_names = true;
    if (!google::protobuf::util::MessageToJsonString(spec, &json, o).ok())
      throw std::runtime_error("spec cannot be written as JSON");
    write_file_atomically(dir + "/spec.json", json + "\n");
    std::string vtk_args;
    if (wants_vtk(spec)) {
      fs::remove_all(fs::path(dir) / "vtk");  // nothing of an earlier run may be taken for this one's
      vtk_args = " --vtk " + sh_quote(dir + "/vtk") + " --vtk-max-records " + std::to_string(opt_.max_vtk_records) +
                 " --vtk-max-bytes " + std::to_string(opt_.max_vtk_bytes);
    }
    const std::string script = "#!/bin/sh\n# pendulard job " + job.id + "\nexec " + sh_quote(opt_.runner) +
                               " job --job-id " + sh_quote(job.id) + " --spec " + sh_quote(dir + "/spec.json") +
                               " --result " + sh_quote(dir + "/result.pb") + " --progress " +
                               sh_quote(dir + "/progress.pb") + " --threads " + std::to_string(opt_.cpus_per_job) +
                               vtk_args + "\n";
    write_file_atomically(dir + "/run.sh", script);
    fs::permissions(dir + "/run.sh", fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec);
  } catch (const std::exception& e) {
    spdlog::error("job {}: cannot prepare its Slurm files in {}: {}", job.id, dir, e.what());
    end(job.id, JobState::failed, std::string("cannot prepare the Slurm job's files: ") + e.what());
    return;
  }
  std::vector<std::string> argv = {"sbatch", "--parsable", "--requeue", "--job-name=" + job_name(job.id),
                                   "--cpus-per-task=" + std::to_string(opt_.cpus_per_job),
                                   "--time=" + opt_.time_limit, "--chdir=" + dir, "--output=" + dir + "/slurm.out",
                                   "--open-mode=append"};
  if (!opt_.partition.empty()) argv.push_back("--partition=" + opt_.partition);
  argv.push_back(dir + "/run.sh");
  const CommandResult r = run_command(argv, kCommandTimeoutS);
  const std::string sid = first_line(r.out).substr(0, first_line(r.out).find(';'));
  if (r.exit_code != 0 || sid.empty() || sid.find_first_not_of("0123456789") != std::string::npos) {
    const std::string why = first_line(r.err.empty() ? r.out : r.err);
    spdlog::error("job {}: sbatch failed: {}", job.id, why);
    end(job.id, JobState::failed, "sbatch refused the job: " + why);
    return;
  }
  store_.set_slurm_job_id(job.id, sid);
  Track t;
  t.slurm_id = sid;
  t.attempts_seen = job.attempts;
  tracks_[job.id] = t;
  spdlog::info("job {} ({}) submitted to Slurm as job {}", job.id, job.kind, sid);
}

std::map<std::string, SlurmExecutor::SlurmState> SlurmExecutor::squeue_states(std::map<std::string, std::string>* by_name) {
  std::map<std::string, SlurmState> out;
  const CommandResult r = run_command({"squeue", "--json"}, kCommandTimeoutS);
  if (r.exit_code != 0) {
    spdlog::warn("slurm: squeue --json failed: {}", first_line(r.err));
    throw std::runtime_error("squeue failed");
  }
  const nlohmann::json doc = nlohmann::json::parse(r.out, nullptr, false);
  if (doc.is_discarded() || !doc.contains("jobs")) throw std::runtime_error("squeue --json printed no jobs list");
  for (const auto& j : doc["jobs"]) {
    const std::string sid = id_text(j.value("job_id", nlohmann::json()));
    if (sid.empty()) continue;
    SlurmState s;
    s.state = state_of(j);
    const auto& rc = j.value("restart_cnt", nlohmann::json());
    s.restart_count = static_cast<int>(rc.is_number() ? rc.get<long long>() : 0);
    const auto& reason = j.value("state_reason", nlohmann::json());
    s.reason = reason.is_string() ? reason.get<std::string>() : "";
    out[sid] = s;
    if (by_name) {
      const auto& name = j.value("name", nlohmann::json());
      if (name.is_string() && name.get<std::string>().rfind("pendular-", 0) == 0) {
        // Several with one name (a requeue keeps its id): the newest, highest id, wins.
        auto& slot = (*by_name)[name.get<std::string>()];
        if (slot.empty() || std::stoll(sid) > std::stoll(slot)) slot = sid;
      }
    }
  }
  return out;
}

std::optional<SlurmExecutor::SlurmState> SlurmExecutor::scontrol_state(const std::string& slurm_id) {
  const CommandResult r = run_command({"scontrol", "show", "job", "-o", slurm_id}, kCommandTimeoutS);
  if (r.exit_code != 0) return std::nullopt;  // "Invalid job id specified": purged
  SlurmState s;
  auto field = [&](const std::string& key) -> std::string {
    const auto k = r.out.find(" " + key + "=");
    if (k == std::string::npos) return "";
    const auto b = k + key.size() + 2;
    return r.out.substr(b, r.out.find_first_of(" \n", b) - b);
  };
  s.state = field("JobState");
  s.reason = field("Reason");
  const std::string rc = field("Restarts");
  s.restart_count = rc.empty() ? 0 : std::atoi(rc.c_str());
  return s;
}

void SlurmExecutor::read_progress(const std::string& id, Track& t) {
  const std::string path = job_dir(id) + "/progress.pb";
  const long long m = mtime_ns(path);
  if (m == 0 || m == t.progress_mtime_ns) return;
  t.progress_mtime_ns = m;
  v1::JobProgress p;
  try {
    if (!p.ParseFromString(read_file(path))) return;
  } catch (const std::exception&) {
    return;
  }
  p.set_id(id);
  p.set_state("running");
  hooks_.publish(p);
  const auto now = std::chrono::steady_clock::now();
  if (now - t.last_persist >= kPersistInterval) {
    t.last_persist = now;
    try {
      store_.set_progress(id, p.fraction());
    } catch (const std::exception& e) {
      spdlog::warn("job {}: progress not stored: {}", id, e.what());
    }
  }
}

void SlurmExecutor::take_in_vtk(const std::string& id, const v1::RunOutput& out) {
  const fs::path src = fs::path(job_dir(id)) / "vtk";
  const std::string dest = job_vtk_dir(opt_.data_dir, id);
  std::vector<std::string> names;
  for (const auto& f : out.vtk_files()) names.push_back(f.name());
  // Taken in at an earlier look whose store write failed: the manifest is there and complete.
  try {
    if (read_vtk_manifest(dest, id).files_size() == out.vtk_files_size() && !fs::exists(src)) return;
  } catch (const VtkFilesLost&) {
  }
  remove_vtk_files(dest);
  fs::create_directories(dest);
  for (const auto& f : out.vtk_files()) {
    if (f.name().empty() || f.name().find('/') != std::string::npos || f.name() == "." || f.name() == "..")
      throw VtkFilesLost("the result file lists a VTK file outside its directory: '" + f.name() + "'");
    checked_vtk_file(src.string(), f);  // as the node wrote it: size and CRC-32
    std::error_code ec;
    fs::rename(src / f.name(), fs::path(dest) / f.name(), ec);
    if (ec) {  // another file system: copy, then let the work directory's copy go
      fs::copy_file(src / f.name(), fs::path(dest) / f.name(), fs::copy_options::overwrite_existing);
      fs::remove(src / f.name(), ec);
    }
  }
  for (const auto& f : out.vtk_files()) checked_vtk_file(dest, f);  // and as they landed here
  keep_vtk_files(dest, id, names);
  std::error_code ec;
  fs::remove_all(src, ec);
}

void SlurmExecutor::finish(const std::string& id, Track& t, const SlurmState& s) {
  const std::string path = job_dir(id) + "/result.pb";
  std::error_code ec;
  if (fs::exists(path, ec)) {
    v1::RunOutput out;
    std::string why;
    std::string bytes;
    try {
      bytes = read_file(path);
    } catch (const std::exception& e) {
      why = e.what();
    }
    if (why.empty() && !decode_run_output(bytes, &out, &why)) why = "result file " + path + ": " + why;
    if (!why.empty()) {
      spdlog::error("job {}: Slurm job {} left a damaged result: {}", id, t.slurm_id, why);
      end(id, JobState::failed, "its result could not be ingested: " + why);
      return;
    }
    if (out.job_id() != id) {
      end(id, JobState::failed, "result file " + path + " belongs to job " + out.job_id() + ", not this one");
      return;
    }
    if (out.cancelled()) {
      end(id, JobState::cancelled, "cancelled by request");
      return;
    }
    if (!out.failure().empty()) {
      end(id, JobState::failed, out.failure());
      return;
    }
    const std::string vtk_dest = out.vtk_files_size() > 0 ? job_vtk_dir(opt_.data_dir, id) : std::string();
    if (!vtk_dest.empty()) {
      try {
        take_in_vtk(id, out);
      } catch (const std::exception& e) {
        spdlog::error("job {}: Slurm job {} left VTK records that cannot be taken in: {}", id, t.slurm_id, e.what());
        remove_vtk_files(vtk_dest);
        end(id, JobState::failed, std::string("its VTK records could not be taken in: ") + vtk_write_failure(e, opt_.data_dir));
        return;
      }
    }
    std::vector<std::string> series;
    series.reserve(static_cast<std::size_t>(out.series_size()));
    for (const auto& row : out.series()) series.push_back(row.SerializeAsString());
    try {
      // One transaction, taken only while the job is running: a second look finds it succeeded
      // and writes nothing, so the result lands exactly once.
      if (store_.complete_job(id, out.summary().SerializeAsString(), series)) {
        spdlog::info("job {} succeeded on Slurm (job {}, attempt {}): {} rows ingested", id, t.slurm_id,
                     out.attempt() + 1, series.size());
        hooks_.publish_end(id, "succeeded");
      } else if (!vtk_dest.empty()) {
        remove_vtk_files(vtk_dest);  // the job ended otherwise meanwhile: no records kept
      }
      tracks_.erase(id);
    } catch (const StoreError& e) {
      spdlog::error("job {}: its Slurm result cannot be stored yet: {}; retrying at the next poll", id, e.what());
    }
    return;
  }
  if (s.state == "CANCELLED") {
    end(id, JobState::cancelled, t.cancel_requested ? "cancelled by request" : "cancelled in Slurm (scancel)");
    return;
  }
  end(id, JobState::failed,
      "Slurm job " + t.slurm_id + " ended " + (s.state.empty() ? "(no longer known to Slurm)" : s.state) +
          (s.reason.empty() || s.reason == "None" ? "" : " (" + s.reason + ")") + " without a result; see " +
          job_dir(id) + "/slurm.out");
}

void SlurmExecutor::poll() {
  std::set<std::string> cancels;
  {
    std::lock_guard<std::mutex> g(mu_);
    cancels.swap(cancels_);
  }
  for (const auto& id : cancels) {
    auto it = tracks_.find(id);
    if (it == tracks_.end()) continue;
    it->second.cancel_requested = true;
    const CommandResult r = run_command({"scancel", it->second.slurm_id}, kCommandTimeoutS);
    if (r.exit_code != 0) spdlog::warn("job {}: scancel {} failed: {}", id, it->second.slurm_id, first_line(r.err));
    else spdlog::info("job {}: scancel {}", id, it->second.slurm_id);
  }
  // New work: every queued job becomes a Slurm job now; Slurm does the queueing.
  for (;;) {
    {
      std::lock_guard<std::mutex> g(mu_);
      if (stopping_) return;
    }
    std::optional<JobRow> job;
    try {
      job = store_.claim_next_job("slurm");
    } catch (const std::exception& e) {
      spdlog::error("slurm: cannot claim jobs: {}", e.what());
      break;
    }
    if (!job) break;
    submit(*job);
  }
  if (tracks_.empty()) return;
  std::map<std::string, SlurmState> states;
  try {
    states = squeue_states(nullptr);
  } catch (const std::exception&) {
    return;  // Slurm is not answering: look again at the next poll, change nothing
  }
  std::vector<std::string> ids;
  for (const auto& [id, t] : tracks_) ids.push_back(id);
  for (const auto& id : ids) {
    auto it = tracks_.find(id);
    if (it == tracks_.end()) continue;
    Track& t = it->second;
    std::optional<SlurmState> s;
    if (auto f = states.find(t.slurm_id); f != states.end()) s = f->second;
    else s = scontrol_state(t.slurm_id);
    if (s && !terminal(s->state)) {
      if (s->restart_count + 1 > t.attempts_seen) {
        t.attempts_seen = s->restart_count + 1;
        spdlog::warn("job {}: Slurm requeued job {} (restart {}); it stays one job, attempt {}", id, t.slurm_id,
                     s->restart_count, t.attempts_seen);
        try {
          store_.set_attempts(id, t.attempts_seen);
        } catch (const std::exception& e) {
          spdlog::warn("job {}: attempts not stored: {}", id, e.what());
        }
        if (t.attempts_seen > opt_.max_attempts && !t.cancel_requested) {
          run_command({"scancel", t.slurm_id}, kCommandTimeoutS);
          end(id, JobState::failed,
              "Slurm restarted it " + std::to_string(s->restart_count) + " times (pendulard --max-attempts " +
                  std::to_string(opt_.max_attempts) + ")");
          continue;
        }
      }
      read_progress(id, t);
      continue;
    }
    finish(id, t, s.value_or(SlurmState{}));
  }
}

void SlurmExecutor::loop() {
  for (;;) {
    try {
      poll();
    } catch (const std::exception& e) {
      spdlog::error("slurm: {}", e.what());
    }
    std::unique_lock<std::mutex> lock(mu_);
    cv_.wait_for(lock, std::chrono::milliseconds(opt_.poll_ms), [&] { return stopping_ || woken_; });
    if (stopping_) return;
    woken_ = false;
  }
}

}  // namespace pendular::server
