#include "experiment_service.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <map>
#include <random>

namespace pendular::server {

namespace v1 = pendular::v1;

namespace {

std::string random_id(const char* prefix) {
  static std::mutex mu;
  static std::mt19937_64 rng{std::random_device{}()};
  std::lock_guard<std::mutex> g(mu);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%s%012llx", prefix, static_cast<unsigned long long>(rng() & 0xffffffffffffULL));
  return buf;
}

grpc::Status spec_status(const SpecError& e, const std::string& prefix = "") {
  return {e.resource ? grpc::StatusCode::RESOURCE_EXHAUSTED : grpc::StatusCode::INVALID_ARGUMENT, prefix + e.message};
}

void to_proto(const JobRow& j, v1::Job* out) {
  out->set_id(j.id);
  out->set_state(to_string(j.state));
  out->set_attempts(j.attempts);
  out->set_progress(j.progress);
  out->set_error(j.error);
  out->set_kind(j.kind);
  out->set_campaign_id(j.campaign_id);
  out->set_priority(j.priority);
  out->set_created_at(j.created_at);
  out->set_started_at(j.started_at);
  out->set_finished_at(j.finished_at);
  if (!out->mutable_spec()->ParseFromString(j.spec)) out->clear_spec();  // a row always holds a valid spec
}

bool terminal(JobState s) { return s == JobState::succeeded || s == JobState::failed || s == JobState::cancelled; }

grpc::Status no_job(const std::string& id) {
  return {grpc::StatusCode::NOT_FOUND, "no job " + id + " (see `pendular jobs`)"};
}

std::optional<grpc::Status> check_room(const Store& store, const ExperimentLimits& limits, int adding) {
  const int queued = store.count_jobs(JobState::queued);
  if (queued + adding > limits.max_queued_jobs)
    return grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED,
                        "the queue holds " + std::to_string(queued) + " job(s); adding " + std::to_string(adding) +
                            " exceeds this daemon's limit of " + std::to_string(limits.max_queued_jobs) +
                            " queued jobs (pendulard --max-queued-jobs)");
  return std::nullopt;
}

}  // namespace

grpc::Status ExperimentServiceImpl::SubmitExperiment(grpc::ServerContext*, const v1::SubmitExperimentRequest* req,
                                                     v1::SubmitExperimentResponse* resp) {
  const v1::ExperimentSpec spec = with_defaults(req->spec());
  if (auto e = validate(spec, limits_)) return spec_status(*e, "spec.");
  JobRow row;
  row.id = random_id("j-");
  row.kind = kind_of(spec);
  row.spec = spec.SerializeAsString();
  row.priority = req->priority();
  row.idempotency_key = req->idempotency_key();
  row.theta_deg = spec.fluid().theta_deg();
  row.suction_pa = spec.fluid().suction_pa();
  row.confining_pa = spec.has_triaxial() ? spec.triaxial().confining_pa() : 0;
  row.seed = static_cast<std::int64_t>(spec.scene().seed());
  // A retry finds its job even when the queue has filled up since.
  if (!row.idempotency_key.empty())
    if (auto existing = store_.job_by_idempotency_key(row.idempotency_key)) {
      resp->set_id(existing->id);
      return grpc::Status::OK;
    }
  if (auto full = check_room(store_, limits_, 1)) return *full;
  bool inserted = false;
  const JobRow got = store_.insert_job(row, &inserted);
  if (inserted) queue_.notify();
  resp->set_id(got.id);
  return grpc::Status::OK;
}

grpc::Status ExperimentServiceImpl::SubmitCampaign(grpc::ServerContext*, const v1::SubmitCampaignRequest* req,
                                                   v1::SubmitCampaignResponse* resp) {
  const auto& c = req->campaign();
  const v1::ExperimentSpec base = with_defaults(c.base());
  if (!base.has_triaxial())
    return {grpc::StatusCode::INVALID_ARGUMENT, "campaign.base must be a triaxial spec (peaks are fitted over sigma3)"};
  std::vector<double> thetas(c.theta_deg().begin(), c.theta_deg().end());
  std::vector<double> suctions(c.suctions_pa().begin(), c.suctions_pa().end());
  std::vector<double> confining(c.confining_pa().begin(), c.confining_pa().end());
  std::vector<std::uint64_t> seeds(c.seeds().begin(), c.seeds().end());
  if (thetas.empty()) thetas.push_back(base.fluid().theta_deg());
  if (suctions.empty()) suctions.push_back(base.fluid().suction_pa());
  if (confining.empty()) confining.push_back(base.triaxial().confining_pa());
  if (seeds.empty()) seeds.push_back(base.scene().seed());
  const std::size_t n = thetas.size() * suctions.size() * confining.size() * seeds.size();
  if (n > static_cast<std::size_t>(limits_.max_queued_jobs))
    return {grpc::StatusCode::RESOURCE_EXHAUSTED, "campaign expands to " + std::to_string(n) +
                                                      " jobs, more than this daemon's limit of " +
                                                      std::to_string(limits_.max_queued_jobs) + " queued jobs"};
  const std::string campaign_id = random_id("c-");
  std::vector<JobRow> jobs;
  for (double th : thetas)
    for (double su : suctions)
      for (double s3 : confining)
        for (std::uint64_t seed : seeds) {
          v1::ExperimentSpec s = base;
          s.mutable_fluid()->set_theta_deg(th);
          s.mutable_fluid()->set_suction_pa(su);
          s.mutable_triaxial()->set_confining_pa(s3);
          s.mutable_scene()->set_seed(seed);
          if (auto e = validate(s, limits_)) return spec_status(*e, "campaign: ");
          JobRow row;
          row.id = random_id("j-");
          row.campaign_id = campaign_id;
          row.kind = "triaxial";
          row.spec = s.SerializeAsString();
          row.priority = req->priority();
          row.theta_deg = th;
          row.suction_pa = su;
          row.confining_pa = s3;
          row.seed = static_cast<std::int64_t>(seed);
          jobs.push_back(std::move(row));
        }
  if (auto full = check_room(store_, limits_, static_cast<int>(jobs.size()))) return *full;
  std::string id;
  auto ids = store_.insert_campaign(campaign_id, c.SerializeAsString(), req->idempotency_key(), jobs, &id);
  queue_.notify();
  resp->set_campaign_id(id);
  for (const auto& j : ids) resp->add_job_ids(j);
  return grpc::Status::OK;
}

grpc::Status ExperimentServiceImpl::GetJob(grpc::ServerContext*, const v1::GetJobRequest* req, v1::Job* resp) {
  auto j = store_.get_job(req->id());
  if (!j) return no_job(req->id());
  to_proto(*j, resp);
  return grpc::Status::OK;
}

grpc::Status ExperimentServiceImpl::ListJobs(grpc::ServerContext*, const v1::ListJobsRequest* req,
                                             v1::ListJobsResponse* resp) {
  JobFilter f;
  if (!req->state().empty()) {
    JobState s;
    if (!parse_job_state(req->state(), s))
      return {grpc::StatusCode::INVALID_ARGUMENT,
              "state must be one of queued, running, succeeded, failed, cancelled, got '" + req->state() + "'"};
    f.state = s;
  }
  f.campaign_id = req->campaign_id();
  f.limit = req->page_size() == 0 ? 100 : req->page_size();
  if (f.limit < 1 || f.limit > 1000)
    return {grpc::StatusCode::INVALID_ARGUMENT, "page_size must be in [1, 1000], got " + std::to_string(f.limit)};
  if (!req->page_token().empty()) {
    try {
      f.after_seq = std::stoll(req->page_token());
    } catch (...) {
      return {grpc::StatusCode::INVALID_ARGUMENT, "page_token is not one this server gave out"};
    }
  }
  auto rows = store_.list_jobs(f);
  for (const auto& j : rows) to_proto(j, resp->add_jobs());
  if (static_cast<int>(rows.size()) == f.limit) resp->set_next_page_token(std::to_string(rows.back().seq));
  return grpc::Status::OK;
}

grpc::Status ExperimentServiceImpl::WatchJob(grpc::ServerContext* ctx, const v1::WatchJobRequest* req,
                                             grpc::ServerWriter<v1::JobProgress>* writer) {
  std::uint64_t version = 0;
  for (;;) {
    auto j = store_.get_job(req->id());
    if (!j) return no_job(req->id());
    v1::JobProgress p;
    std::uint64_t v = 0;
    // The newest live progress when there is one (the last one, for a job
    // that just ended); the store's view otherwise.
    if (queue_.wait_progress(j->id, terminal(j->state) ? 0 : version, 0, &p, &v)) {
      version = v;
    } else {
      p.set_id(j->id);
      p.set_fraction(j->progress);
      p.set_eta_s(terminal(j->state) ? 0 : -1);
    }
    p.set_state(to_string(j->state));
    if (!writer->Write(p)) return grpc::Status::OK;  // the watcher went away
    if (terminal(j->state)) return grpc::Status::OK;
    // Wait for the next update, but look at the store at least every second:
    // that is how a queued job's start, or its end, is seen.
    for (int i = 0; i < 10 && !ctx->IsCancelled(); ++i) {
      if (queue_.wait_progress(j->id, version, 100, &p, &v)) break;
    }
    if (ctx->IsCancelled()) return grpc::Status::CANCELLED;
  }
}

grpc::Status ExperimentServiceImpl::CancelJob(grpc::ServerContext*, const v1::CancelJobRequest* req, v1::Job* resp) {
  auto state = store_.cancel_queued_job(req->id());
  if (!state) return no_job(req->id());
  if (*state == JobState::cancelled) queue_.publish_end(req->id(), "cancelled");
  if (*state == JobState::running) queue_.cancel_running(req->id());
  auto j = store_.get_job(req->id());
  to_proto(*j, resp);
  return grpc::Status::OK;
}

grpc::Status ExperimentServiceImpl::GetResults(grpc::ServerContext*, const v1::GetResultsRequest* req,
                                               v1::GetResultsResponse* resp) {
  auto j = store_.get_job(req->id());
  if (!j) return no_job(req->id());
  if (j->state != JobState::succeeded)
    return {grpc::StatusCode::FAILED_PRECONDITION,
            "job " + j->id + " is " + to_string(j->state) + "; results exist once it has succeeded"};
  auto summary = store_.job_summary(j->id);
  if (!summary || !resp->mutable_summary()->ParseFromString(*summary))
    return {grpc::StatusCode::DATA_LOSS, "results of job " + j->id + " cannot be read"};
  const int page = req->page_size() == 0 ? 10000 : req->page_size();
  if (page < 1 || page > 100000)
    return {grpc::StatusCode::INVALID_ARGUMENT, "page_size must be in [1, 100000], got " + std::to_string(page)};
  std::int64_t offset = 0;
  if (!req->page_token().empty()) {
    try {
      offset = std::stoll(req->page_token());
    } catch (...) {
      return {grpc::StatusCode::INVALID_ARGUMENT, "page_token is not one this server gave out"};
    }
  }
  for (const auto& bytes : store_.job_series(j->id, offset, page))
    if (!resp->add_series()->ParseFromString(bytes))
      return {grpc::StatusCode::DATA_LOSS, "a result row of job " + j->id + " cannot be read"};
  if (offset + resp->series_size() < store_.job_series_count(j->id))
    resp->set_next_page_token(std::to_string(offset + resp->series_size()));
  return grpc::Status::OK;
}

MohrCoulomb fit_mohr_coulomb(const std::vector<std::pair<double, double>>& pts) {
  MohrCoulomb out;
  const double n = static_cast<double>(pts.size());
  if (pts.size() < 2) return out;
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (auto [x, y] : pts) {
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  const double den = n * sxx - sx * sx;
  if (std::abs(den) <= 1e-12 * n * sxx) return out;  // all at one sigma3
  const double kp = (n * sxy - sx * sy) / den;
  const double b = (sy - kp * sx) / n;
  if (kp <= 1) return out;  // no friction: the fit says nothing physical
  out.ok = true;
  out.friction_deg = std::asin((kp - 1) / (kp + 1)) * 180.0 / M_PI;
  out.cohesion_pa = b / (2 * std::sqrt(kp));
  double ss = 0;
  for (auto [x, y] : pts) ss += (y - kp * x - b) * (y - kp * x - b);
  out.residual_pa = std::sqrt(ss / n);
  if (pts.size() > 2) {
    // se(Kp) = sqrt(ss / (n - 2) / Sxx), and d(phi)/d(Kp) = 2 / ((Kp + 1)^2 cos(phi)).
    const double sxx_c = sxx - sx * sx / n;
    const double se_kp = std::sqrt(ss / (n - 2) / sxx_c);
    const double dphi = 2.0 / ((kp + 1) * (kp + 1) * std::cos(out.friction_deg * M_PI / 180.0));
    out.friction_stderr_deg = se_kp * dphi * 180.0 / M_PI;
  }
  return out;
}

CohesionAtFriction cohesion_at_friction(const std::vector<std::pair<double, double>>& pts, double friction_deg) {
  CohesionAtFriction out;
  if (pts.empty() || !(friction_deg > 0 && friction_deg < 90)) return out;
  const double sn = std::sin(friction_deg * M_PI / 180.0);
  const double kp = (1 + sn) / (1 - sn);
  double sum = 0, sum2 = 0;
  for (auto [s3, s1] : pts) {
    const double c = (s1 - kp * s3) / (2 * std::sqrt(kp));
    sum += c;
    sum2 += c * c;
  }
  const double n = static_cast<double>(pts.size());
  out.ok = true;
  out.mean_pa = sum / n;
  if (pts.size() > 1) out.stderr_pa = std::sqrt(std::max(0.0, (sum2 - n * out.mean_pa * out.mean_pa) / (n - 1)) / n);
  return out;
}

grpc::Status ExperimentServiceImpl::GetCampaignSummary(grpc::ServerContext*,
                                                       const v1::GetCampaignSummaryRequest* req,
                                                       v1::CampaignSummary* resp) {
  std::vector<std::string> ids{req->campaign_id()};
  for (const auto& m : req->merge_campaign_ids())
    if (std::find(ids.begin(), ids.end(), m) == ids.end()) ids.push_back(m);
  std::vector<JobRow> jobs;
  for (const auto& id : ids) {
    JobFilter f;
    f.campaign_id = id;
    f.limit = 1000000;
    auto some = store_.list_jobs(f);
    if (some.empty()) return {grpc::StatusCode::NOT_FOUND, "no campaign " + id};
    jobs.insert(jobs.end(), std::make_move_iterator(some.begin()), std::make_move_iterator(some.end()));
  }
  resp->set_campaign_id(req->campaign_id());
  resp->set_jobs_total(static_cast<int>(jobs.size()));
  struct Group {
    std::vector<std::pair<double, double>> peaks;
    double saturation = 0;
    int n = 0;
  };
  std::map<std::pair<double, double>, Group> groups;
  int ok = 0;
  for (const auto& j : jobs) {
    auto& g = groups[{j.theta_deg, j.suction_pa}];
    if (j.state != JobState::succeeded) continue;
    auto bytes = store_.job_summary(j.id);
    v1::ResultSummary s;
    if (!bytes || !s.ParseFromString(*bytes)) continue;
    ++ok;
    auto* pt = resp->add_points();
    pt->set_job_id(j.id);
    pt->set_theta_deg(j.theta_deg);
    pt->set_suction_pa(j.suction_pa);
    pt->set_confining_pa(j.confining_pa);
    pt->set_seed(static_cast<std::uint64_t>(j.seed));
    pt->set_saturation(s.saturation());
    pt->set_peak_p_pa(s.peak_p_pa());
    pt->set_peak_q_pa(s.peak_q_pa());
    pt->set_p_cont_at_peak_pa(s.p_cont_at_peak_pa());
    pt->set_q_cont_at_peak_pa(s.q_cont_at_peak_pa());
    // Peak q = sigma1 - sigma3 at constant lateral sigma3.
    g.peaks.emplace_back(j.confining_pa, j.confining_pa + s.peak_q_pa());
    g.saturation += s.saturation();
    ++g.n;
  }
  resp->set_jobs_succeeded(ok);
  // The dry reference: every suction-0 peak (theta means nothing without liquid).
  std::vector<std::pair<double, double>> dry_peaks;
  for (const auto& [key, g] : groups)
    if (key.second == 0) dry_peaks.insert(dry_peaks.end(), g.peaks.begin(), g.peaks.end());
  const MohrCoulomb dry = fit_mohr_coulomb(dry_peaks);
  if (dry.ok) {
    resp->set_dry_friction_deg(dry.friction_deg);
    resp->set_dry_cohesion_pa(dry.cohesion_pa);
  }
  for (const auto& [key, g] : groups) {
    auto* row = resp->add_rows();
    row->set_theta_deg(key.first);
    row->set_suction_pa(key.second);
    row->set_jobs(g.n);
    if (g.n > 0) row->set_saturation(g.saturation / g.n);
    auto fit = fit_mohr_coulomb(g.peaks);
    if (fit.ok) {
      row->set_cohesion_pa(fit.cohesion_pa);
      row->set_friction_deg(fit.friction_deg);
      row->set_fit_residual_pa(fit.residual_pa);
      row->set_friction_stderr_deg(fit.friction_stderr_deg);
    }
    if (dry.ok) {
      const CohesionAtFriction c = cohesion_at_friction(g.peaks, dry.friction_deg);
      if (c.ok) {
        row->set_cohesion_at_dry_phi_pa(c.mean_pa - dry.cohesion_pa);
        row->set_cohesion_at_dry_phi_stderr_pa(c.stderr_pa);
      }
    }
  }
  return grpc::Status::OK;
}

}  // namespace pendular::server
