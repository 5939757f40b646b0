#include "commands_jobs.h"

#include <google/protobuf/util/json_util.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <random>
#include <set>
#include <sstream>
#include <thread>

#include "pendular/v1/experiments.grpc.pb.h"
#include "job_calls.h"
#include "job_labels.h"
#include "plot.h"
#include "result_layout.h"
#include "plot_wet.h"
#include "units.h"
#include "vtk_fetch.h"

namespace pendular::client {

namespace v1 = pendular::v1;

namespace {

std::unique_ptr<v1::ExperimentService::Stub> stub(const Connection& conn) {
  return v1::ExperimentService::NewStub(conn.channel);
}

v1::JobStatus status_of(const v1::Job& j) {
  v1::JobStatus s;
  s.set_id(j.id());
  s.set_state(j.state());
  s.set_attempts(j.attempts());
  s.set_progress(j.progress());
  s.set_error(j.error());
  s.set_owner(j.owner());
  s.set_slurm_job_id(j.slurm_job_id());
  // What the job is, from its spec as run (the daemon's defaults applied).
  const auto& spec = j.spec();
  s.set_kind(j.kind());
  s.set_menisci(spec.fluid().menisci());
  const bool wet = !spec.fluid().menisci().empty() && spec.fluid().menisci() != "dry";
  if (wet && spec.fluid().has_theta_deg()) s.set_theta_deg(spec.fluid().theta_deg());
  if (wet && spec.fluid().suction_pa() > 0) s.set_suction_pa(spec.fluid().suction_pa());
  if (spec.has_triaxial()) s.set_confining_pa(spec.triaxial().confining_pa());
  s.set_campaign_id(j.campaign_id());
  s.set_created_at(j.created_at());
  return s;
}

// A result directory pendular-run --out wrote (DIR/result.json), read back in the common layout.
struct ResultDir {
  std::string kind;
  v1::ResultSummary summary;
  std::vector<v1::SeriesRow> series;
};
std::optional<ResultDir> read_result_dir(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_directory(path, ec)) return std::nullopt;
  const std::string file = result_json_path(path);
  std::ifstream in(file);
  if (!in) throw CliError(kUsage, path + " is a directory without result.json (pendular-run --out DIR writes one)");
  std::stringstream text;
  text << in.rdbuf();
  ResultDir d;
  std::string why;
  if (!parse_result_json(text.str(), &d.kind, &d.summary, &d.series, &why))
    throw CliError(kUsage, file + ": " + why);
  return d;
}

// A fresh key per CLI invocation: the CLI's own retries reuse it, so a submit
// that reached the daemon but lost its answer never makes a second job.
std::string new_idempotency_key() {
  std::random_device rd;
  std::ostringstream s;
  s << std::hex << rd() << rd() << rd() << rd();
  return s.str();
}

// Calls `f` until it is not UNAVAILABLE, at most three times.
template <typename F>
grpc::Status with_retries(const Connection& conn, F f) {
  grpc::Status st;
  for (int attempt = 0; attempt < 3; ++attempt) {
    auto c = conn.context();
    st = f(c.get());
    if (st.error_code() != grpc::StatusCode::UNAVAILABLE) return st;
    std::this_thread::sleep_for(std::chrono::milliseconds(300 * (attempt + 1)));
  }
  return st;
}

// Flags common to submit commands; unset ones leave the spec (or its defaults) alone.
struct SpecFlags {
  std::string file;
  std::optional<int> particles, threads;
  std::optional<std::uint64_t> seed;
  std::optional<std::string> pressure, confining, suction, young;
  std::optional<double> max_strain, inertial_number, theta, friction, compaction_friction, record_interval,
      vtk_interval;
  std::optional<std::string> menisci, wetting, preparation;
  std::string key, packing;
  bool as_prepared = false;
  int priority = 0;

  void add(CLI::App* c, bool triaxial, bool isotropic) {
    c->add_option("-f,--file", file, "Spec as JSON (protobuf JSON mapping of pendular.v1.ExperimentSpec); flags override it");
    c->add_option("--particles", particles, "Number of spheres (default 2000)");
    c->add_option("--seed", seed, "RNG seed of the sample (default 1)");
    c->add_option("--threads", threads, "OpenMP threads for this job (default 1)");
    c->add_option("--friction", friction, "Contact friction angle φ in degrees (default 30)");
    c->add_option("--young", young,
                  "The contact law's Y with unit (Pa, kPa, MPa, GPa), e.g. 50MPa (default: Table 1, 50MPa; "
                  "linear: kn = 2 Y R1 R2 / (R1 + R2))");
    CLI::Option* prep =
        c->add_option("--preparation", preparation,
                      "The sample: paper (default: calibrated to the paper's dry friction angle, 30.1°), dense or "
                      "loose (docs/calibration.md)")
            ->check(CLI::IsMember({"paper", "dense", "loose"}));
    c->add_option("--compaction-friction", compaction_friction,
                  "Instead of --preparation: contact friction during compaction, degrees (preset custom)")
        ->excludes(prep);
    c->add_option("--theta", theta, "Contact angle θ in degrees (a wet test: needs a suction)");
    c->add_option("--menisci", menisci,
                  "contacts_then_stretched (the paper's; default with a suction or --theta), contacts_only, "
                  "all_admissible, or dry (default without them; refused with them)");
    if (triaxial) {
      c->add_option("--confining", confining, "Confining stress σ3 with unit, e.g. 20kPa (default 20kPa)");
      c->add_option("--max-strain", max_strain, "Largest axial strain (default 0.2)");
      c->add_option("--inertial-number", inertial_number, "Target inertial number, sets the loading rate (default 1e-3)");
      c->add_option("--record-interval", record_interval, "Axial strain between records (default 0.001)");
      c->add_option("--suction", suction, "Suction u_c with unit (Pa, kPa, MPa), e.g. 20kPa: a wet test");
      c->add_option("--wetting", wetting,
                    "Wet tests: before_loading (default: compacted dry as the dry test of the same seed, then "
                    "wetted at σ3) or during_compaction (compacted wet)");
    }
    if (isotropic) c->add_option("--pressure", pressure, "Mean stress p with unit, e.g. 10kPa (default 10kPa)");
    c->add_option("--vtk-interval", vtk_interval,
                  triaxial ? "VTK records kept with the job: axial strain between loading records, e.g. 0.01 "
                             "(fetch them with pendular results ID --vtk DIR)"
                           : "VTK records kept with the job: steps between records while the servo works, e.g. "
                             "5000 (the states at rest always; fetch them with pendular results ID --vtk DIR)");
    c->add_option("--packing", packing,
                  "Start from this packing file instead of a random cloud (sent with the spec, at most pendulard "
                  "--max-packing-mb): xyzr with a '# cell Lx Ly Lz' header (pendular-run isotropic --save) or a "
                  "LAMMPS data file (atom_style sphere); SI units");
    c->add_flag("--as-prepared", as_prepared,
                "With --packing: no compaction, the packing must already be at the protocol's stress")
        ->needs("--packing");
    c->add_option("--key", key,
                  "Idempotency key: a resubmit with the same key and the same spec returns the same job (or "
                  "campaign); another spec, or this one under changed daemon defaults, makes a new one");
    c->add_option("--priority", priority, "Higher runs first; FIFO within a priority")->capture_default_str();
  }

  v1::ExperimentSpec spec() const {
    v1::ExperimentSpec s;
    if (!file.empty()) {
      std::ifstream in(file);
      if (!in) throw units::UnitError("-f " + file + " cannot be read");
      std::stringstream text;
      text << in.rdbuf();
      auto st = google::protobuf::util::JsonStringToMessage(text.str(), &s);
      if (!st.ok()) throw units::UnitError("-f " + file + " is not a valid spec: " + std::string(st.message()));
    }
    if (particles) s.mutable_scene()->set_particles(*particles);
    if (seed) s.mutable_scene()->set_seed(*seed);
    if (threads) s.set_threads(*threads);
    if (friction) s.mutable_scene()->mutable_material()->set_friction_deg(*friction);
    if (young) {
      // 0 in the spec means "the default": a stated 0 must not quietly become 50 MPa.
      const double y = units::parse_modulus_pa(*young, "--young");
      if (!(y > 0)) throw units::UnitError("--young: " + *young + " is not a stiffness; give a modulus > 0, e.g. 50MPa");
      s.mutable_scene()->mutable_material()->set_young_pa(y);
    }
    // Flags override the file: a preset drops the file's friction, a friction makes it custom.
    if (preparation) {
      s.mutable_preparation()->set_preset(*preparation);
      s.mutable_preparation()->clear_compaction_friction_deg();
    }
    if (compaction_friction) {
      s.mutable_preparation()->set_preset("custom");
      s.mutable_preparation()->set_compaction_friction_deg(*compaction_friction);
    }
    if (theta) s.mutable_fluid()->set_theta_deg(*theta);
    if (menisci) s.mutable_fluid()->set_menisci(*menisci);
    if (suction) s.mutable_fluid()->set_suction_pa(units::parse_pressure_pa(*suction, "--suction"));
    if (vtk_interval) s.mutable_outputs()->set_vtk_interval(*vtk_interval);
    if (!packing.empty()) {
      std::ifstream in(packing, std::ios::binary);
      if (!in) throw units::UnitError("--packing " + packing + " cannot be read");
      std::stringstream text;
      text << in.rdbuf();
      auto* p = s.mutable_scene()->mutable_packing();
      p->set_content(text.str());
      p->set_name(std::filesystem::path(packing).filename().string());
      if (as_prepared) p->set_as_prepared(true);
    }
    return s;
  }
  void triaxial_into(v1::ExperimentSpec& s) const {
    auto* t = s.mutable_triaxial();
    if (confining) t->set_confining_pa(units::parse_pressure_pa(*confining, "--confining"));
    if (max_strain) t->set_max_axial_strain(*max_strain);
    if (inertial_number) t->set_inertial_number(*inertial_number);
    if (wetting) t->set_wetting(*wetting);
    if (record_interval) s.mutable_outputs()->set_record_strain_interval(*record_interval);
  }
};

int submit(Context& ctx, const v1::ExperimentSpec& spec, const SpecFlags& f) {
  v1::SubmitExperimentRequest req;
  *req.mutable_spec() = spec;
  req.set_idempotency_key(f.key.empty() ? new_idempotency_key() : f.key);
  req.set_priority(f.priority);
  auto conn = ctx.connection();
  v1::SubmitExperimentResponse resp;
  check(with_retries(conn, [&](grpc::ClientContext* c) { return stub(conn)->SubmitExperiment(c, req, &resp); }), conn);
  print_message(resp, ctx.format(), *ctx.out);
  return kOk;
}

std::vector<v1::SeriesRow> fetch_series(const Connection& conn, const std::string& id, v1::ResultSummary* summary) {
  return job_series(conn, id, summary);
}

// Summary fields of a triaxial's loading: an isotropic or swcc job has none (they would print 0).
const std::vector<std::string> kTriaxialOnly = {
    "peak_q_pa",        "peak_p_pa",         "phi_peak_deg",      "residual_q_pa",      "eta_cont_peak",
    "p_cont_at_peak_pa", "q_cont_at_peak_pa", "strain_at_peak",    "residual_p_pa",      "phi_residual_deg",
    "max_lateral_error", "axial_strain_rate_per_s", "inertial_number", "loading_steps"};

// One row per suction: the SWCC (S_r against u_c) and the capillary stresses (Eq. 17, 18).
// csv: SI columns as pendular-run's swcc.csv; table: kPa and % with the units in the header.
void print_swcc_rows(const std::vector<v1::SeriesRow>& series, Format fmt, const v1::ResultSummary& summary,
                     std::ostream& out) {
  char buf[512];
  if (fmt == Format::csv) {
    write_series_csv(out, "swcc", series);  // the columns of pendular-run's swcc.csv
    return;
  }
  print_message(summary, Format::table, out, kTriaxialOnly);
  std::snprintf(buf, sizeof buf, "%10s %10s %8s %9s %7s %9s %11s %11s %13s %10s\n", "u_c[kPa]", "S_r[%]", "menisci",
                "porosity", "Z[-]", "p[kPa]", "p_cap[kPa]", "p_chi[kPa]", "p_gamma[kPa]", "overlap[-]");
  out << buf;
  for (const auto& r : series) {
    std::snprintf(buf, sizeof buf, "%10.4g %10.4g %8lld %9.4f %7.3f %9.4f %11.4f %11.4f %13.4f %10.4f\n",
                  r.suction_pa() / 1e3, 100 * r.saturation(), static_cast<long long>(r.menisci()), r.porosity(),
                  r.coordination(), r.p_pa() / 1e3, r.p_cap_pa() / 1e3, r.p_chi_pa() / 1e3, r.p_gamma_pa() / 1e3,
                  r.overlapping_menisci_fraction());
    out << buf;
  }
}

std::string bar(double f, int width) {
  const int n = static_cast<int>(std::round(std::clamp(f, 0.0, 1.0) * width));
  return "[" + std::string(static_cast<std::size_t>(n), '#') + std::string(static_cast<std::size_t>(width - n), '.') + "]";
}

std::string duration(double s) {
  if (s < 0) return "?";
  char buf[32];
  if (s < 90) std::snprintf(buf, sizeof buf, "%.0f s", s);
  else std::snprintf(buf, sizeof buf, "%.0f min %02.0f s", std::floor(s / 60), std::fmod(s, 60));
  return buf;
}

}  // namespace

namespace {

// pendular submit triaxial
void add_submit_triaxial(CLI::App* submit_cmd, Context& ctx, std::function<int()>& action) {
  auto* c = submit_cmd->add_subcommand("triaxial", "Triaxial compression at constant σ3 (and suction)");
  auto f = std::make_shared<SpecFlags>();
  f->add(c, true, false);
  c->callback([&ctx, &action, f] {
    action = [&ctx, f] {
      auto s = f->spec();
      f->triaxial_into(s);
      return submit(ctx, s, *f);
    };
  });
}

// pendular submit isotropic
void add_submit_isotropic(CLI::App* submit_cmd, Context& ctx, std::function<int()>& action) {
  auto* c = submit_cmd->add_subcommand("isotropic", "Isotropic compaction to a mean stress (and suction)");
  auto f = std::make_shared<SpecFlags>();
  f->add(c, false, true);
  c->add_option("--suction", f->suction, "Suction u_c with unit, e.g. 20kPa: a wet compaction");
  c->callback([&ctx, &action, f] {
    action = [&ctx, f] {
      auto s = f->spec();
      auto* iso = s.mutable_isotropic();
      if (f->pressure) iso->set_pressure_pa(units::parse_pressure_pa(*f->pressure, "--pressure"));
      return submit(ctx, s, *f);
    };
  });
}

// pendular submit swcc
void add_submit_swcc(CLI::App* submit_cmd, Context& ctx, std::function<int()>& action) {
  auto* c = submit_cmd->add_subcommand("swcc", "Suction path at fixed p: the soil–water characteristic curve");
  auto f = std::make_shared<SpecFlags>();
  auto suctions = std::make_shared<std::string>();
  f->add(c, false, true);
  c->add_option("--suctions", *suctions, "Suctions with unit, e.g. 1kPa,2kPa,5kPa");
  c->callback([&ctx, &action, f, suctions] {
    action = [&ctx, f, suctions] {
      auto s = f->spec();
      auto* w = s.mutable_swcc();
      if (f->pressure) w->set_pressure_pa(units::parse_pressure_pa(*f->pressure, "--pressure"));
      if (!suctions->empty())
        for (double p : units::parse_pressure_list_pa(*suctions, "--suctions")) w->add_suctions_pa(p);
      return submit(ctx, s, *f);
    };
  });
}

// pendular submit campaign
void add_submit_campaign(CLI::App* submit_cmd, Context& ctx, std::function<int()>& action) {
  auto* c = submit_cmd->add_subcommand("campaign", "A θ × suction × σ3 × seed grid of triaxial compressions");
  auto f = std::make_shared<SpecFlags>();
  auto thetas = std::make_shared<std::string>(), suctions = std::make_shared<std::string>(),
       confinings = std::make_shared<std::string>("10kPa,20kPa"), seeds = std::make_shared<std::string>();
  f->add(c, true, false);
  c->remove_option(c->get_option("--theta"));
  c->remove_option(c->get_option("--suction"));
  c->remove_option(c->get_option("--confining"));
  c->remove_option(c->get_option("--seed"));
  c->add_option("--theta", *thetas, "Contact angles in degrees, e.g. 0,20,40,60");
  c->add_option("--suction", *suctions,
                "Suctions with unit, e.g. 0,20kPa,300kPa (0 is the dry reference; the others run wet, "
                "contacts_then_stretched unless --menisci names another mode)");
  c->add_option("--confining", *confinings, "Confining stresses σ3 with unit")->capture_default_str();
  c->add_option("--seeds", *seeds, "Sample seeds, e.g. 1,2 (default 1)");
  c->callback([&ctx, &action, f, thetas, suctions, confinings, seeds] {
    action = [&ctx, f, thetas, suctions, confinings, seeds] {
      v1::SubmitCampaignRequest req;
      auto* camp = req.mutable_campaign();
      auto base = f->spec();
      f->triaxial_into(base);
      *camp->mutable_base() = base;
      if (!thetas->empty())
        for (double t : units::parse_number_list(*thetas, "--theta")) camp->add_theta_deg(t);
      if (!suctions->empty())
        for (double p : units::parse_pressure_list_pa(*suctions, "--suction")) camp->add_suctions_pa(p);
      for (double p : units::parse_pressure_list_pa(*confinings, "--confining")) camp->add_confining_pa(p);
      if (!seeds->empty())
        for (double s : units::parse_number_list(*seeds, "--seeds")) {
          if (s < 1 || s != std::floor(s)) throw units::UnitError("--seeds must be positive integers");
          camp->add_seeds(static_cast<std::uint64_t>(s));
        }
      req.set_idempotency_key(f->key.empty() ? new_idempotency_key() : f->key);
      req.set_priority(f->priority);
      auto conn = ctx.connection();
      v1::SubmitCampaignResponse resp;
      check(with_retries(conn, [&](grpc::ClientContext* cc) { return stub(conn)->SubmitCampaign(cc, req, &resp); }),
            conn);
      print_message(resp, ctx.format(), *ctx.out);
      return int{kOk};
    };
  });
}

// pendular jobs
void add_jobs_command(CLI::App& app, Context& ctx, std::function<int()>& action) {
  auto* c = app.add_subcommand("jobs", "List jobs, newest first: id, state, progress, kind, θ, u_c, σ3, menisci, campaign");
  auto oldest = std::make_shared<bool>(false);
  c->add_flag("--oldest-first", *oldest, "List in submission order instead");
  auto state = std::make_shared<std::string>(), campaign = std::make_shared<std::string>();
  auto owner = std::make_shared<std::string>();
  auto limit = std::make_shared<int>(1000);
  c->add_option("--owner", *owner, "Only jobs of this user (a user sees only their own; an admin anyone's)");
  c->add_option("--state", *state, "Only jobs in this state")
      ->check(CLI::IsMember({"queued", "running", "succeeded", "failed", "cancelled"}));
  c->add_option("--campaign", *campaign, "Only jobs of this campaign");
  c->add_option("--limit", *limit, "Most jobs to list")->capture_default_str()->check(CLI::PositiveNumber);
  c->callback([&ctx, &action, state, campaign, owner, limit, oldest] {
    action = [&ctx, state, campaign, owner, limit, oldest] {
      auto conn = ctx.connection();
      std::vector<v1::JobStatus> all;
      std::string token;
      do {
        v1::ListJobsRequest req;
        req.set_state(*state);
        req.set_campaign_id(*campaign);
        req.set_owner(*owner);
        req.set_newest_first(!*oldest);
        req.set_page_size(std::min(*limit - static_cast<int>(all.size()), 1000));
        req.set_page_token(token);
        v1::ListJobsResponse resp;
        auto cc = conn.context();
        check(stub(conn)->ListJobs(cc.get(), req, &resp), conn);
        for (const auto& j : resp.jobs()) all.push_back(status_of(j));
        token = resp.next_page_token();
      } while (!token.empty() && static_cast<int>(all.size()) < *limit);
      std::vector<const google::protobuf::Message*> rows;
      for (const auto& s : all) rows.push_back(&s);
      print_rows(rows, ctx.format(), *ctx.out);
      return int{kOk};
    };
  });
}

// pendular status
void add_status_command(CLI::App& app, Context& ctx, std::function<int()>& action) {
  auto* c = app.add_subcommand("status", "One job: id, state, progress, error, kind, θ, u_c, σ3 (or p), menisci, campaign");
  auto id = std::make_shared<std::string>();
  c->add_option("ID", *id, "Job id")->required();
  c->callback([&ctx, &action, id] {
    action = [&ctx, id] {
      auto conn = ctx.connection();
      v1::GetJobRequest req;
      req.set_id(*id);
      v1::Job job;
      auto cc = conn.context();
      check(stub(conn)->GetJob(cc.get(), req, &job), conn);
      print_message(status_of(job), ctx.format(), *ctx.out);
      return int{kOk};
    };
  });
}

// pendular watch
void add_watch_command(CLI::App& app, Context& ctx, std::function<int()>& action) {
  auto* c = app.add_subcommand("watch", "Follow a job live: a progress bar with phase, strain, stresses and ETA");
  auto id = std::make_shared<std::string>();
  c->add_option("ID", *id, "Job id")->required();
  c->callback([&ctx, &action, id] {
    action = [&ctx, id] {
      auto conn = ctx.connection();
      grpc::ClientContext cc;  // no deadline: a watch lasts as long as the job
      v1::WatchJobRequest req;
      req.set_id(*id);
      auto reader = stub(conn)->WatchJob(&cc, req);
      v1::JobProgress p;
      std::string state;
      const bool tty = ::isatty(1);
      const bool json = ctx.format() == Format::json;
      while (reader->Read(&p)) {
        state = p.state();
        if (json) {
          *ctx.out << to_json(p) << "\n" << std::flush;
          continue;
        }
        char line[256];
        std::snprintf(line, sizeof line, "%s %5.1f %%  %-9s %-13s εa %.4f  p %.2f kPa  q %.2f kPa  ETA %s",
                      bar(p.fraction(), 30).c_str(), p.fraction() * 100, p.state().c_str(), p.phase().c_str(),
                      p.strain(), p.p_pa() / 1e3, p.q_pa() / 1e3, duration(p.eta_s()).c_str());
        *ctx.out << (tty ? "\r" : "") << line << (tty ? "\033[K" : "\n") << std::flush;
      }
      if (tty && !json) *ctx.out << "\n";
      check(reader->Finish(), conn);
      if (state != "succeeded") throw CliError(kFailure, "job " + *id + " ended " + state);
      return int{kOk};
    };
  });
}

// pendular cancel
void add_cancel_command(CLI::App& app, Context& ctx, std::function<int()>& action) {
  auto* c = app.add_subcommand("cancel", "Cancel a queued or running job");
  auto id = std::make_shared<std::string>();
  c->add_option("ID", *id, "Job id")->required();
  c->callback([&ctx, &action, id] {
    action = [&ctx, id] {
      auto conn = ctx.connection();
      v1::CancelJobRequest req;
      req.set_id(*id);
      v1::Job job;
      auto cc = conn.context();
      check(stub(conn)->CancelJob(cc.get(), req, &job), conn);
      print_message(status_of(job), ctx.format(), *ctx.out);
      return int{kOk};
    };
  });
}

// pendular results
void add_results_command(CLI::App& app, Context& ctx, std::function<int()>& action) {
  auto* c = app.add_subcommand("results", "A finished job's summary and time series (-o json: both; -o csv: the series)");
  auto id = std::make_shared<std::string>();
  auto vtk = std::make_shared<std::string>();
  c->add_option("ID", *id, "Job id")->required();
  c->add_option("--vtk", *vtk,
                "Fetch the job's VTK records (outputs.vtk_interval) into DIR instead, each file checked against "
                "the daemon's manifest (size, CRC-32); DIR is left as it was unless every file arrives whole");
  c->callback([&ctx, &action, id, vtk] {
    action = [&ctx, id, vtk] {
      auto conn = ctx.connection();
      if (!vtk->empty()) {
        const VtkFetched got = fetch_vtk(conn, *id, *vtk);
        if (ctx.format() == Format::json)
          *ctx.out << "{\"vtk_dir\": \"" << got.dir << "\", \"files\": " << got.files
                   << ", \"bytes\": " << got.bytes << "}\n";
        else
          *ctx.out << got.files << " VTK files (" << got.bytes << " bytes) of job " << *id << " in " << got.dir
                   << " (open the .pvd files in ParaView)\n";
        return int{kOk};
      }
      v1::ResultSummary summary;
      auto series = fetch_series(conn, *id, &summary);
      v1::GetJobRequest jreq;
      jreq.set_id(*id);
      v1::Job job;
      auto jc = conn.context();
      check(stub(conn)->GetJob(jc.get(), jreq, &job), conn);
      // The one result layout: what pendular-run writes for the same kind of run.
      if (ctx.format() == Format::json) {
        *ctx.out << result_json(job.kind(), summary, series) << "\n";
      } else if (ctx.format() == Format::csv) {
        write_series_csv(*ctx.out, job.kind(), series);
      } else {
        // What the job is first (kind, theta, u_c, sigma3, menisci, campaign), then its protocol's
        // own results (no triaxial columns for a suction path or a compaction).
        print_message(status_of(job), Format::table, *ctx.out, {"attempts", "error", "owner", "slurm_job_id"});
        *ctx.out << "\n";
        if (job.kind() == "swcc") {
          print_swcc_rows(series, ctx.format(), summary, *ctx.out);
        } else {
          print_message(summary, Format::table, *ctx.out,
                        job.kind() == "triaxial" ? std::vector<std::string>{} : kTriaxialOnly);
          *ctx.out << "(" << series.size() << " time-series rows: -o csv or -o json prints them)\n";
        }
      }
      return int{kOk};
    };
  });
}

// pendular summary
void add_summary_command(CLI::App& app, Context& ctx, std::function<int()>& action) {
  auto* c = app.add_subcommand("summary", "A campaign's Mohr–Coulomb cohesion c, friction angle φ and Sr by θ and suction");
  auto ids = std::make_shared<std::vector<std::string>>();
  auto points = std::make_shared<bool>(false);
  c->add_option("CAMPAIGN", *ids,
                "Campaign id; more ids are fitted together with the first (e.g. other seeds, the dry reference)")
      ->required();
  c->add_flag("--points", *points,
              "Print one row per job instead: peak p, q (total stresses) and p_cont, q_cont at the largest "
              "q_cont/p_cont (contact stresses), Pa");
  c->callback([&ctx, &action, ids, points] {
    action = [&ctx, ids, points] {
      auto conn = ctx.connection();
      v1::GetCampaignSummaryRequest req;
      req.set_campaign_id(ids->front());
      for (std::size_t i = 1; i < ids->size(); ++i) req.add_merge_campaign_ids((*ids)[i]);
      v1::CampaignSummary s;
      auto cc = conn.context();
      check(stub(conn)->GetCampaignSummary(cc.get(), req, &s), conn);
      if (ctx.format() == Format::json) {
        *ctx.out << to_json_with_nulls(s) << "\n";  // what was not estimated is null, never 0
      } else {
        std::vector<const google::protobuf::Message*> rows;
        if (*points)
          for (const auto& r : s.points()) rows.push_back(&r);
        else
          for (const auto& r : s.rows()) rows.push_back(&r);
        print_rows(rows, ctx.format(), *ctx.out);
        if (ctx.format() == Format::table) {
          // The dry reference's fit with its errors, so that a zero c is visibly zero (or not).
          auto pm = [](bool has, double v, double scale) {
            char b[32];
            if (!has) return std::string("n/a");
            std::snprintf(b, sizeof b, "%.4g", v / scale);
            return std::string(b);
          };
          if (s.has_dry_friction_deg())
            *ctx.out << "dry reference: c = " << pm(true, s.dry_cohesion_pa(), 1e3) << " ± "
                     << pm(s.has_dry_cohesion_stderr_pa(), s.dry_cohesion_stderr_pa(), 1e3) << " kPa, φ = "
                     << pm(true, s.dry_friction_deg(), 1) << " ± "
                     << pm(s.has_dry_friction_stderr_deg(), s.dry_friction_stderr_deg(), 1) << " deg\n";
          if (s.has_dry_friction_c0_deg())
            *ctx.out << "dry reference with c = 0 (σ1 = Kp σ3 through the origin): φ = "
                     << pm(true, s.dry_friction_c0_deg(), 1) << " deg\n";
          *ctx.out << s.jobs_succeeded() << " of " << s.jobs_total() << " jobs succeeded\n";
        }
      }
      return int{kOk};
    };
  });
}

// pendular plot
void add_plot_command(CLI::App& app, Context& ctx, std::function<int()>& action) {
  auto* c = app.add_subcommand(
      "plot",
      "Plot a job (triaxial: q–εa, εv–εa; swcc: Sr–u_c and p_cap, p_χ, p_γ–Sr) or a campaign (strength: c and φ "
      "against θ; capillary: p_cap, q_cap, η_cap against εa; failure: q–p in total and contact stresses) with gnuplot");
  auto ids = std::make_shared<std::vector<std::string>>();
  auto out = std::make_shared<std::string>(), figure = std::make_shared<std::string>("strength");
  auto suction = std::make_shared<std::string>("20kPa"), confining = std::make_shared<std::string>("20kPa");
  auto seed = std::make_shared<std::uint64_t>(0);
  c->add_option("ID", *ids,
                "Job id (j-…), campaign id (c-…) or a pendular-run --out directory; more campaign ids are merged "
                "with the first (other seeds, the dry reference); several swcc or several triaxial jobs (or "
                "directories) go on one figure, labelled by what sets them apart (θ, u_c, σ3, …)")
      ->required();
  c->add_option("--out", *out, "Output file, .png or .svg")->required();
  c->add_option("--figure", *figure, "Campaign figure: strength (Fig. 10), capillary (Figs. 17, 18) or failure (Fig. 19)")
      ->check(CLI::IsMember({"strength", "capillary", "failure"}))
      ->capture_default_str();
  c->add_option("--suction", *suction, "capillary figure: the campaign's suction to draw, with unit")->capture_default_str();
  c->add_option("--confining", *confining, "capillary figure: the campaign's σ3 to draw, with unit")->capture_default_str();
  c->add_option("--seed", *seed, "capillary figure: only the jobs of this sample seed (default: every seed)");
  c->callback([&ctx, &action, ids, out, figure, suction, confining, seed] {
    action = [&ctx, ids, out, figure, suction, confining, seed] {
      const std::string& id = ids->front();
      // pendular-run --out directories: no daemon needed.
      if (auto first = read_result_dir(id)) {
        if (*figure != "strength")
          throw CliError(kUsage, "plot: --figure is for campaigns; " + id + " is one run's directory");
        if (ids->size() == 1 && first->kind != "swcc") {
          char title[64];
          std::snprintf(title, sizeof title, "%s, %d particles", id.c_str(), first->summary.particles());
          plot_job(first->kind, id, first->series, *out, title);
        } else {
          std::vector<std::string> labels;
          std::vector<std::vector<v1::SeriesRow>> all;
          std::string kind;
          std::set<int> particles;
          for (const auto& dir : *ids) {
            auto d = read_result_dir(dir);
            if (!d) throw CliError(kUsage, "plot: mix of directories and ids (" + id + ", " + dir + ")");
            if (d->kind != "swcc" && d->kind != "triaxial")
              throw CliError(kUsage, "plot: several runs go on one figure only for swcc or triaxial runs; " + dir +
                                         " is " + (d->kind.empty() ? "unknown" : d->kind));
            if (!kind.empty() && d->kind != kind)
              throw CliError(kUsage, "plot: one figure takes runs of one kind; " + dir + " is " + d->kind +
                                         ", " + ids->front() + " is " + kind);
            kind = d->kind;
            particles.insert(d->summary.particles());
            labels.push_back(std::filesystem::path(dir).filename().string());
            all.push_back(std::move(d->series));
          }
          if (kind == "swcc") {
            plot_swcc_jobs(labels, all, *out);
          } else {
            std::vector<TriaxialCurve> curves;
            for (std::size_t i = 0; i < labels.size(); ++i) curves.push_back({labels[i], std::move(all[i])});
            std::string title = std::to_string(ids->size()) + " runs";  // a run directory keeps no spec
            if (particles.size() == 1) title += ", " + std::to_string(*particles.begin()) + " particles";
            plot_triaxial_jobs(title, curves, *out);
          }
        }
        *ctx.out << *out << "\n";
        return int{kOk};
      }
      const bool campaign = id.rfind("c-", 0) == 0;
      for (const auto& other : *ids)
        if ((other.rfind("c-", 0) == 0) != campaign)
          throw CliError(kUsage, "plot: mix of job and campaign ids (" + id + ", " + other + ")");
      if (!campaign && *figure != "strength")
        throw CliError(kUsage, "plot: --figure is for campaigns; " + id + " is a job (its figure depends on its kind)");
      auto conn = ctx.connection();
      if (campaign) {
        v1::GetCampaignSummaryRequest req;
        req.set_campaign_id(id);
        for (std::size_t i = 1; i < ids->size(); ++i) req.add_merge_campaign_ids((*ids)[i]);
        v1::CampaignSummary s;
        auto cc = conn.context();
        check(stub(conn)->GetCampaignSummary(cc.get(), req, &s), conn);
        if (*figure == "strength") {
          plot_campaign(s, *out);
        } else if (*figure == "failure") {
          plot_campaign_failure(s, *out);
        } else {
          const double su = units::parse_pressure_pa(*suction, "--suction");
          const double s3 = units::parse_pressure_pa(*confining, "--confining");
          std::vector<CampaignJobSeries> jobs;
          for (const auto& p : s.points()) {
            if (std::abs(p.suction_pa() - su) > 1e-9 * su || std::abs(p.confining_pa() - s3) > 1e-9 * s3) continue;
            if (*seed != 0 && p.seed() != *seed) continue;
            jobs.push_back({p, fetch_series(conn, p.job_id(), nullptr)});
          }
          if (jobs.empty() && *seed != 0)
            throw CliError(kFailure, "plot: campaign " + s.campaign_id() + " has no job of seed " +
                                         std::to_string(*seed) + " at --suction " + *suction + " and --confining " +
                                         *confining);
          plot_campaign_capillary(s.campaign_id(), su, s3, jobs, *out);
        }
      } else {
        // One job, or several of one kind on one figure: suction paths labelled by θ and meniscus
        // mode; triaxial tests by what sets them apart (θ, u_c, σ3, …), what they share in the title.
        std::vector<v1::Job> jobs;
        for (const auto& jid : *ids) {
          v1::GetJobRequest req;
          req.set_id(jid);
          v1::Job j;
          auto cc = conn.context();
          check(stub(conn)->GetJob(cc.get(), req, &j), conn);
          if (ids->size() > 1 && j.kind() != "swcc" && j.kind() != "triaxial")
            throw CliError(kUsage, "plot: several jobs go on one figure only for swcc or triaxial jobs; " + jid +
                                       " is " + j.kind());
          if (!jobs.empty() && j.kind() != jobs.front().kind())
            throw CliError(kUsage, "plot: one figure takes jobs of one kind; " + jid + " is " + j.kind() + ", " +
                                       jobs.front().id() + " is " + jobs.front().kind());
          jobs.push_back(std::move(j));
        }
        const FigureLabels names = figure_labels(jobs);
        if (jobs.size() == 1) {
          plot_job(jobs[0].kind(), id, fetch_series(conn, id, nullptr), *out, names.common);
        } else if (jobs.front().kind() == "swcc") {
          std::vector<std::string> labels;
          std::vector<std::vector<v1::SeriesRow>> all;
          for (const auto& j : jobs) {
            char label[128];
            std::snprintf(label, sizeof label, "θ = %g°, %s", j.spec().fluid().theta_deg(),
                          j.spec().fluid().menisci().c_str());
            labels.emplace_back(label);
            all.push_back(fetch_series(conn, j.id(), nullptr));
          }
          plot_swcc_jobs(labels, all, *out);
        } else {
          std::vector<TriaxialCurve> curves;
          for (std::size_t i = 0; i < jobs.size(); ++i)
            curves.push_back({names.curves[i], fetch_series(conn, jobs[i].id(), nullptr)});
          plot_triaxial_jobs(names.common, curves, *out);
        }
      }
      *ctx.out << *out << "\n";
      return int{kOk};
    };
  });
}

}  // namespace

// One function per subcommand (below, in the order --help lists them); this only registers them.
void add_job_commands(CLI::App& app, Context& ctx, std::function<int()>& action) {
  auto* submit_cmd = app.add_subcommand("submit", "Queue an experiment or a campaign on the daemon");
  submit_cmd->require_subcommand(1);
  add_submit_triaxial(submit_cmd, ctx, action);
  add_submit_isotropic(submit_cmd, ctx, action);
  add_submit_swcc(submit_cmd, ctx, action);
  add_submit_campaign(submit_cmd, ctx, action);
  add_jobs_command(app, ctx, action);
  add_status_command(app, ctx, action);
  add_watch_command(app, ctx, action);
  add_cancel_command(app, ctx, action);
  add_results_command(app, ctx, action);
  add_summary_command(app, ctx, action);
  add_plot_command(app, ctx, action);
}

}  // namespace pendular::client
