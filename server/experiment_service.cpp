#include "experiment_service.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <map>
#include <random>
#include <set>
#include <unordered_set>

#include "experiments/mohr_coulomb.h"
#include "format.h"
#include "spec_packing.h"
#include "store_status.h"
#include "tables/fnv.h"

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
  out->set_owner(j.owner);
  out->set_slurm_job_id(j.slurm_job_id);
  out->set_executor(j.executor);
  if (!out->mutable_spec()->ParseFromString(j.spec)) out->clear_spec();  // a row always holds a valid spec
  leave_out_packing_content(out->mutable_spec());  // a page of jobs stays small
}

// Someone else's job: the same words whether or not it exists would leak less, but a user who
// mistyped an id is better served by NOT_FOUND, and ids are random.
grpc::Status not_yours(const std::string& what, const std::string& id) {
  return {grpc::StatusCode::PERMISSION_DENIED, what + " " + clip(id, kMaxIdBytes) + " belongs to another user"};
}

grpc::Status no_job(const std::string& id) {
  return {grpc::StatusCode::NOT_FOUND, "no job " + clip(id, kMaxIdBytes) + " (see `pendular jobs`)"};
}

grpc::Status queue_full(int queued, std::size_t adding, const ExperimentLimits& limits) {
  return {grpc::StatusCode::RESOURCE_EXHAUSTED,
          "the queue holds " + std::to_string(queued) + " job(s); adding " + std::to_string(adding) +
              " exceeds this daemon's limit of " + std::to_string(limits.max_queued_jobs) +
              " queued jobs (pendulard --max-queued-jobs)"};
}

// An id field: present, and of a length pendulard ever gives out (a longer one
// cannot exist, and is answered without echoing it whole).
std::optional<grpc::Status> check_id(const std::string& field, const std::string& value, bool job) {
  if (value.empty()) return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, field + " must not be empty");
  if (value.size() > kMaxIdBytes)
    return grpc::Status(grpc::StatusCode::NOT_FOUND, std::string(job ? "no job " : "no campaign ") +
                                                         clip(value, kMaxIdBytes) + " (ids are at most " +
                                                         std::to_string(kMaxIdBytes) + " bytes)");
  return std::nullopt;
}

std::optional<grpc::Status> check_key(const std::string& key) {
  if (key.size() > kMaxKeyBytes)
    return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT,
                        "idempotency_key must be at most " + std::to_string(kMaxKeyBytes) + " bytes, got " +
                            std::to_string(key.size()));
  return std::nullopt;
}

// The key a submission is stored under: the client's key scoped by what this daemon will run, the
// spec with its defaults applied. A retry (same key, same spec) finds its job; but after a default
// changes (a preset recalibrated, say), the same request resolves to another experiment, and a
// resubmit must run that, not hand back a job run under the old defaults (`pendular reproduce`
// resubmits everything on a rerun).
std::string scoped_key(const std::string& key, const std::string& resolved) {
  if (key.empty()) return key;
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx",
                static_cast<unsigned long long>(pendular::tables::detail::fnv1a64(resolved.data(), resolved.size())));
  return key + "@" + hex;
}

// The number of jobs a campaign expands to, or nullopt past `limit` (checked
// factor by factor, so no product can overflow before the check).
std::optional<std::uint64_t> grid_size(const std::vector<std::size_t>& axes, std::uint64_t limit) {
  std::uint64_t n = 1;
  for (std::size_t a : axes) {
    if (a != 0 && n > limit / a) return std::nullopt;
    n *= a;
  }
  return n;
}

// A WatchJob refused before it opens: finishes at once with `status`.
class RefusedWatch final : public grpc::ServerWriteReactor<v1::JobProgress> {
 public:
  explicit RefusedWatch(const grpc::Status& status) { Finish(status); }
  void OnDone() override { delete this; }
};

}  // namespace

ExperimentServiceImpl::ExperimentServiceImpl(Store& store, JobQueue& queue, ExperimentLimits limits,
                                             ServiceOptions options)
    : store_(store), queue_(queue), limits_(limits), options_(std::move(options)),
      watchers_(std::make_unique<WatchHub>(store, queue, options_.max_watchers, options_.data_dir)) {
  queue_.set_progress_listener([hub = watchers_.get()] { hub->wake(); });
}

ExperimentServiceImpl::~ExperimentServiceImpl() {
  queue_.set_progress_listener(nullptr);
  watchers_->stop();
}

void ExperimentServiceImpl::stop_streams() { watchers_->stop(); }

grpc::Status ExperimentServiceImpl::SubmitExperiment(grpc::ServerContext* ctx, const v1::SubmitExperimentRequest* req,
                                                     v1::SubmitExperimentResponse* resp) {
  return guarded("SubmitExperiment", options_.data_dir, [&] { return submit_experiment(caller(ctx), req, resp); });
}

grpc::Status ExperimentServiceImpl::submit_experiment(const Caller& who, const v1::SubmitExperimentRequest* req,
                                                      v1::SubmitExperimentResponse* resp) {
  if (auto e = check_key(req->idempotency_key())) return *e;
  const v1::ExperimentSpec spec = with_defaults(req->spec());
  if (auto e = validate(spec, limits_)) return spec_status(*e, "spec.");
  JobRow row;
  row.id = random_id("j-");
  row.kind = kind_of(spec);
  row.spec = spec.SerializeAsString();
  row.priority = req->priority();
  row.idempotency_key = scoped_key(req->idempotency_key(), row.spec);
  row.theta_deg = spec.fluid().theta_deg();
  row.suction_pa = spec.fluid().suction_pa();
  row.confining_pa = spec.has_triaxial() ? spec.triaxial().confining_pa() : 0;
  row.seed = static_cast<std::int64_t>(spec.scene().seed());
  row.owner = who.owner();
  // A retry finds its job even when the queue has filled up since.
  if (!row.idempotency_key.empty())
    if (auto existing = store_.job_by_idempotency_key(row.idempotency_key)) {
      if (!who.may_access(existing->owner)) return not_yours("idempotency key of job", existing->id);
      resp->set_id(existing->id);
      return grpc::Status::OK;
    }
  JobRow got;
  int queued = 0;
  const InsertOutcome outcome = store_.insert_job(row, limits_.max_queued_jobs, &got, &queued);
  if (outcome == InsertOutcome::queue_full) return queue_full(queued, 1, limits_);
  if (outcome == InsertOutcome::existing && !who.may_access(got.owner)) return not_yours("idempotency key of job", got.id);
  if (outcome == InsertOutcome::inserted) queue_.notify();
  resp->set_id(got.id);
  return grpc::Status::OK;
}

grpc::Status ExperimentServiceImpl::SubmitCampaign(grpc::ServerContext* ctx, const v1::SubmitCampaignRequest* req,
                                                   v1::SubmitCampaignResponse* resp) {
  return guarded("SubmitCampaign", options_.data_dir, [&] { return submit_campaign(caller(ctx), req, resp); });
}

grpc::Status ExperimentServiceImpl::submit_campaign(const Caller& who, const v1::SubmitCampaignRequest* req,
                                                    v1::SubmitCampaignResponse* resp) {
  if (auto e = check_key(req->idempotency_key())) return *e;
  const auto& c = req->campaign();
  // Sizes first, before anything is copied or expanded.
  const std::pair<const char*, int> axes[] = {{"campaign.theta_deg", c.theta_deg_size()},
                                              {"campaign.suctions_pa", c.suctions_pa_size()},
                                              {"campaign.confining_pa", c.confining_pa_size()},
                                              {"campaign.seeds", c.seeds_size()}};
  for (const auto& [field, size] : axes)
    if (size > kMaxCampaignValues)
      return {grpc::StatusCode::INVALID_ARGUMENT, std::string(field) + " holds " + std::to_string(size) +
                                                      " values; at most " + std::to_string(kMaxCampaignValues)};
  const auto expands = grid_size({static_cast<std::size_t>(std::max(1, c.theta_deg_size())),
                                  static_cast<std::size_t>(std::max(1, c.suctions_pa_size())),
                                  static_cast<std::size_t>(std::max(1, c.confining_pa_size())),
                                  static_cast<std::size_t>(std::max(1, c.seeds_size()))},
                                 static_cast<std::uint64_t>(limits_.max_queued_jobs));
  if (!expands)
    return {grpc::StatusCode::RESOURCE_EXHAUSTED,
            "campaign expands to " + std::to_string(std::max(1, c.theta_deg_size())) + " x " +
                std::to_string(std::max(1, c.suctions_pa_size())) + " x " +
                std::to_string(std::max(1, c.confining_pa_size())) + " x " + std::to_string(std::max(1, c.seeds_size())) +
                " jobs, more than this daemon's limit of " + std::to_string(limits_.max_queued_jobs) +
                " queued jobs (pendulard --max-queued-jobs)"};
  // The base's meniscus mode is chosen per job (a suction of 0 is the dry reference, the others
  // wet), so with_defaults must not fix it from the base alone; a named mode stays.
  const bool mode_named = !c.base().fluid().menisci().empty();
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
  std::vector<JobRow> jobs;
  jobs.reserve(static_cast<std::size_t>(*expands));
  const std::string campaign_id = random_id("c-");
  const bool dry_named = mode_named && base.fluid().menisci() == "dry";
  const bool theta_given = c.theta_deg_size() > 0 || c.base().fluid().has_theta_deg();
  for (double su : suctions)
    if (dry_named && (su != 0 || theta_given))
      return {grpc::StatusCode::INVALID_ARGUMENT,
              "campaign: fluid.menisci dry with " +
                  (su != 0 ? "campaign.suctions_pa " + format_number(su) + " Pa" : std::string("campaign.theta_deg")) +
                  ": a dry campaign takes no suction or theta; drop fluid.menisci (wet jobs get "
                  "contacts_then_stretched, suction 0 the dry reference) or the suctions and thetas"};
  // A theta asks for a wet campaign, which needs a suction. (Suctions listed, all 0: a dry campaign
  // asked as such; its jobs carry no theta.)
  if (theta_given && c.suctions_pa_size() == 0 && base.fluid().suction_pa() == 0)
    return {grpc::StatusCode::INVALID_ARGUMENT,
            "campaign.suctions_pa must hold a suction > 0 when campaign.theta_deg is given (a theta means a wet "
            "test; add e.g. --suction 20kPa, or drop --theta for a dry campaign)"};
  // A suction of 0 is the dry reference: one job per (sigma3, seed), without a theta, however many
  // thetas the campaign lists (theta means nothing without liquid).
  std::set<std::pair<double, std::uint64_t>> dry_done;
  for (double th : thetas)
    for (double su : suctions)
      for (double s3 : confining)
        for (std::uint64_t seed : seeds) {
          v1::ExperimentSpec s = base;
          const bool dry = su == 0;
          if (dry && !dry_done.insert({s3, seed}).second) continue;
          if (dry) {
            s.mutable_fluid()->clear_theta_deg();
            s.mutable_fluid()->set_menisci("dry");
          } else {
            s.mutable_fluid()->set_theta_deg(th);
            if (!mode_named) s.mutable_fluid()->clear_menisci();
          }
          s.mutable_fluid()->set_suction_pa(su);
          s.mutable_triaxial()->set_confining_pa(s3);
          s.mutable_scene()->set_seed(seed);
          s = with_defaults(s);
          if (auto e = validate(s, limits_)) return spec_status(*e, "campaign: ");
          JobRow row;
          row.id = random_id("j-");
          row.campaign_id = campaign_id;
          row.kind = "triaxial";
          row.spec = s.SerializeAsString();
          row.priority = req->priority();
          row.theta_deg = dry ? 0.0 : th;
          row.suction_pa = su;
          row.confining_pa = s3;
          row.seed = static_cast<std::int64_t>(seed);
          jobs.push_back(std::move(row));
        }
  std::string id;
  std::vector<std::string> ids;
  int queued = 0;
  std::string resolved;  // every job's spec as it will run, in order
  for (const auto& j : jobs) resolved += j.spec;
  const InsertOutcome outcome = store_.insert_campaign(campaign_id, c.SerializeAsString(),
                                                       scoped_key(req->idempotency_key(), resolved),
                                                       jobs, limits_.max_queued_jobs, &id, &ids, &queued,
                                                       who.owner());
  if (outcome == InsertOutcome::queue_full) return queue_full(queued, jobs.size(), limits_);
  if (outcome == InsertOutcome::existing && !who.may_access(store_.campaign_owner(id).value_or("")))
    return not_yours("idempotency key of campaign", id);
  if (outcome == InsertOutcome::inserted) queue_.notify();
  resp->set_campaign_id(id);
  for (const auto& j : ids) resp->add_job_ids(j);
  return grpc::Status::OK;
}

grpc::Status ExperimentServiceImpl::GetJob(grpc::ServerContext* ctx, const v1::GetJobRequest* req, v1::Job* resp) {
  return guarded("GetJob", options_.data_dir, [&]() -> grpc::Status {
    if (auto e = check_id("id", req->id(), true)) return *e;
    auto j = store_.get_job(req->id());
    if (!j) return no_job(req->id());
    if (!caller(ctx).may_access(j->owner)) return not_yours("job", j->id);
    to_proto(*j, resp);
    return grpc::Status::OK;
  });
}

grpc::Status ExperimentServiceImpl::ListJobs(grpc::ServerContext* ctx, const v1::ListJobsRequest* req,
                                             v1::ListJobsResponse* resp) {
  return guarded("ListJobs", options_.data_dir, [&]() -> grpc::Status {
    const Caller who = caller(ctx);
    if (req->campaign_id().size() > kMaxIdBytes) return grpc::Status::OK;  // no campaign has such an id: no jobs
    JobFilter f;
    if (!req->state().empty()) {
      JobState s;
      if (!parse_job_state(req->state(), s))
        return {grpc::StatusCode::INVALID_ARGUMENT,
                "state must be one of queued, running, succeeded, failed, cancelled, got '" + clip(req->state()) + "'"};
      f.state = s;
    }
    f.campaign_id = req->campaign_id();
    f.owner = req->owner();
    if (who.restricted && !who.who.admin) {
      // A user lists their own jobs only; asking for someone else's is refused, not emptied.
      if (!f.owner.empty() && f.owner != who.who.user) return not_yours("owner filter: the jobs of", f.owner);
      f.owner = who.who.user;
    }
    f.newest_first = req->newest_first();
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
  });
}

grpc::ServerWriteReactor<v1::JobProgress>* ExperimentServiceImpl::WatchJob(grpc::CallbackServerContext* ctx,
                                                                           const v1::WatchJobRequest* req) {
  const Caller who = caller(ctx);
  if (who.restricted && !who.who.admin) {
    std::optional<grpc::Status> refused;
    try {
      if (auto j = store_.get_job(req->id()); j && !who.may_access(j->owner)) refused = not_yours("job", j->id);
    } catch (const std::exception&) {
      // The hub answers store faults itself when it opens the stream.
    }
    if (refused) {
      auto* r = new RefusedWatch(*refused);
      return r;
    }
  }
  return watchers_->open(ctx, req);
}

grpc::Status ExperimentServiceImpl::CancelJob(grpc::ServerContext* ctx, const v1::CancelJobRequest* req, v1::Job* resp) {
  return guarded("CancelJob", options_.data_dir, [&]() -> grpc::Status {
    if (auto e = check_id("id", req->id(), true)) return *e;
    if (auto j = store_.get_job(req->id()); j && !caller(ctx).may_access(j->owner)) return not_yours("job", j->id);
    auto state = store_.cancel_queued_job(req->id());
    if (!state) return no_job(req->id());
    if (*state == JobState::cancelled) queue_.publish_end(req->id(), "cancelled");
    if (*state == JobState::running) queue_.cancel_running(req->id());
    auto j = store_.get_job(req->id());
    if (!j) return no_job(req->id());
    to_proto(*j, resp);
    return grpc::Status::OK;
  });
}

grpc::Status ExperimentServiceImpl::GetResults(grpc::ServerContext* ctx, const v1::GetResultsRequest* req,
                                               v1::GetResultsResponse* resp) {
  return guarded("GetResults", options_.data_dir, [&] {
    grpc::Status st = get_results(caller(ctx), req, resp);
    if (!st.ok()) resp->Clear();  // never a partial answer beside an error
    return st;
  });
}

grpc::Status ExperimentServiceImpl::get_results(const Caller& who, const v1::GetResultsRequest* req,
                                                v1::GetResultsResponse* resp) {
  if (auto e = check_id("id", req->id(), true)) return *e;
  auto j = store_.get_job(req->id());
  if (!j) return no_job(req->id());
  if (!who.may_access(j->owner)) return not_yours("job", j->id);
  if (j->state != JobState::succeeded)
    return {grpc::StatusCode::FAILED_PRECONDITION,
            "job " + j->id + " is " + to_string(j->state) + "; results exist once it has succeeded"};
  // Both checksum verified by the store; a failure there is DATA_LOSS naming the job.
  auto stored = store_.job_results(j->id);
  if (!stored || !resp->mutable_summary()->ParseFromString(stored->summary))
    throw StoreError("the results summary of job " + j->id + " is missing or cannot be read", StoreFault::corrupt,
                     j->id);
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
  if (offset < 0 || offset > stored->series_rows)
    return {grpc::StatusCode::INVALID_ARGUMENT, "page_token is not one this server gave out"};
  for (const auto& bytes : store_.job_series(j->id, offset, page))
    if (!resp->add_series()->ParseFromString(bytes))
      throw StoreError("a result row of job " + j->id + " cannot be read", StoreFault::corrupt, j->id);
  if (offset + resp->series_size() < stored->series_rows)
    resp->set_next_page_token(std::to_string(offset + resp->series_size()));
  return grpc::Status::OK;
}

grpc::Status ExperimentServiceImpl::GetCampaignSummary(grpc::ServerContext* ctx,
                                                       const v1::GetCampaignSummaryRequest* req,
                                                       v1::CampaignSummary* resp) {
  return guarded("GetCampaignSummary", options_.data_dir, [&] {
    grpc::Status st = campaign_summary(caller(ctx), req, resp);
    if (!st.ok()) resp->Clear();
    return st;
  });
}

grpc::Status ExperimentServiceImpl::campaign_summary(const Caller& who, const v1::GetCampaignSummaryRequest* req,
                                                     v1::CampaignSummary* resp) {
  if (auto e = check_id("campaign_id", req->campaign_id(), false)) return *e;
  if (req->merge_campaign_ids_size() > kMaxMergedCampaigns)
    return {grpc::StatusCode::INVALID_ARGUMENT, "merge_campaign_ids holds " +
                                                    std::to_string(req->merge_campaign_ids_size()) +
                                                    " ids; at most " + std::to_string(kMaxMergedCampaigns)};
  // Linear-time dedupe, first occurrence kept.
  std::vector<std::string> ids{req->campaign_id()};
  std::unordered_set<std::string> seen{req->campaign_id()};
  for (const auto& m : req->merge_campaign_ids()) {
    if (auto e = check_id("merge_campaign_ids", m, false)) return *e;
    if (seen.insert(m).second) ids.push_back(m);
  }
  std::vector<JobRow> jobs;
  for (const auto& id : ids) {
    JobFilter f;
    f.campaign_id = id;
    f.limit = 1000000;
    auto some = store_.list_jobs(f);
    if (some.empty()) return {grpc::StatusCode::NOT_FOUND, "no campaign " + clip(id, kMaxIdBytes)};
    if (!who.may_access(store_.campaign_owner(id).value_or(some.front().owner))) return not_yours("campaign", id);
    jobs.insert(jobs.end(), std::make_move_iterator(some.begin()), std::make_move_iterator(some.end()));
  }
  resp->set_campaign_id(req->campaign_id());
  resp->set_jobs_total(static_cast<int>(jobs.size()));
  // One row per (theta, suction) of the wet jobs; the dry jobs (suction 0) make one row of their own,
  // whatever theta they carry (theta means nothing without liquid).
  struct Group {
    std::vector<experiments::Peak> peaks;
    double saturation = 0;
    int n = 0, total = 0;
  };
  std::map<std::pair<double, double>, Group> groups;
  int ok = 0;
  for (const auto& j : jobs) {
    auto& g = groups[{j.suction_pa > 0 ? j.theta_deg : 0.0, j.suction_pa}];
    ++g.total;
    if (j.state != JobState::succeeded) continue;
    auto bytes = store_.job_summary(j.id);  // checksum verified: a damaged one is DATA_LOSS, not left out
    v1::ResultSummary s;
    if (!bytes || !s.ParseFromString(*bytes))
      throw StoreError("the results summary of job " + j.id + " is missing or cannot be read", StoreFault::corrupt,
                       j.id);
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
    g.peaks.push_back({j.confining_pa, j.confining_pa + s.peak_q_pa()});
    g.saturation += s.saturation();
    ++g.n;
  }
  resp->set_jobs_succeeded(ok);
  std::vector<experiments::Peak> dry_peaks;
  for (const auto& [key, g] : groups)
    if (key.second == 0) dry_peaks.insert(dry_peaks.end(), g.peaks.begin(), g.peaks.end());
  const experiments::MohrCoulombFit dry = experiments::fit_mohr_coulomb(dry_peaks);
  if (const auto c0 = experiments::cohesionless_friction_deg(dry_peaks)) resp->set_dry_friction_c0_deg(*c0);
  if (dry.ok()) {
    resp->set_dry_friction_deg(*dry.friction_deg);
    resp->set_dry_cohesion_pa(*dry.cohesion_pa);
    if (dry.cohesion_stderr_pa) resp->set_dry_cohesion_stderr_pa(*dry.cohesion_stderr_pa);
    if (dry.friction_stderr_deg) resp->set_dry_friction_stderr_deg(*dry.friction_stderr_deg);
  }
  for (const auto& [key, g] : groups) {
    auto* row = resp->add_rows();
    row->set_theta_deg(key.first);
    row->set_suction_pa(key.second);
    row->set_jobs(g.n);
    row->set_jobs_total(g.total);
    if (g.n > 0) row->set_saturation(g.saturation / g.n);
    const experiments::MohrCoulombFit fit = experiments::fit_mohr_coulomb(g.peaks);
    row->set_confining_levels(static_cast<int>(fit.distinct_sigma3));
    if (fit.cohesion_pa) row->set_cohesion_pa(*fit.cohesion_pa);
    if (fit.friction_deg) row->set_friction_deg(*fit.friction_deg);
    if (fit.residual_pa) row->set_fit_residual_pa(*fit.residual_pa);
    if (fit.friction_stderr_deg) row->set_friction_stderr_deg(*fit.friction_stderr_deg);
    if (fit.cohesion_stderr_pa) row->set_cohesion_stderr_pa(*fit.cohesion_stderr_pa);
    if (!fit.ok()) row->set_no_fit_reason(fit.why);
    const experiments::CohesionEstimate added =
        experiments::added_cohesion_at_dry_friction(g.peaks, dry, /*wet_is_dry=*/key.second == 0);
    if (added.mean_pa) row->set_cohesion_at_dry_phi_pa(*added.mean_pa);
    if (added.stderr_pa) row->set_cohesion_at_dry_phi_stderr_pa(*added.stderr_pa);
  }
  return grpc::Status::OK;
}

}  // namespace pendular::server
