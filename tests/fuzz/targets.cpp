#include "targets.h"

#include <google/protobuf/util/json_util.h>
#include <grpcpp/grpcpp.h>
#include <stdlib.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <optional>

#include "bridge_service.h"
#include "experiment_service.h"
#include "experiment_spec.h"
#include "experiments/validate.h"
#include "job_queue.h"
#include "mutate.h"
#include "server_service.h"
#include "store.h"
#include "table_cache.h"
#include "table_service.h"
#include "tables/fnv.h"
#include "tables/table.h"

namespace pendular::fuzz {

namespace v1 = pendular::v1;

namespace {

Rng rng_for(std::uint64_t seed, std::uint64_t index) {
  std::seed_seq s{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                  static_cast<std::uint32_t>(index), static_cast<std::uint32_t>(index >> 32)};
  return Rng(s);
}
std::uint64_t below(Rng& rng, std::uint64_t n) { return n == 0 ? 0 : rng() % n; }

std::string clip(const std::string& s, std::size_t n = 240) { return s.size() <= n ? s : s.substr(0, n) + "..."; }

// A small scene table, cheap to build (narrow grading, coarse accuracy): the fuzz fixture.
tables::TableSpec small_table_spec() {
  tables::TableSpec ts;
  ts.theta_deg = 20;
  ts.rmin_m = 2.9e-5;
  ts.rmax_m = 3.4e-5;
  ts.suctions_pa = {2e4};
  ts.rel_accuracy = 0.05;
  return ts;
}

// ---- BridgeTable::deserialize ----

class TableDeserialize final : public Target {
 public:
  void setup() override {
    tables::InputError err;
    auto t = tables::BridgeTable::build(small_table_spec(), 1, {}, &err);
    if (!t) throw std::runtime_error("fixture table build failed: " + err.message);
    blob_ = t->serialize();
  }

  Outcome run(std::uint64_t seed, std::uint64_t index) override {
    Rng rng = rng_for(seed, index);
    std::vector<std::uint8_t> b = blob_;
    std::string how;
    const int edits = 1 + static_cast<int>(below(rng, 4));
    for (int k = 0; k < edits; ++k) {
      const auto op = below(rng, 6);
      const std::size_t at = below(rng, b.size());
      if (op < 2 && b.size() >= 8) {  // a field-sized overwrite: an f64 or a u32 at a random offset
        const std::size_t off = below(rng, b.size() - 7);
        if (op == 0) {
          const double v = interesting_double(rng);
          std::memcpy(b.data() + off, &v, 8);
          how += "f64@" + std::to_string(off) + " ";
        } else {
          const auto v = static_cast<std::uint32_t>(interesting_int(rng));
          std::memcpy(b.data() + off, &v, 4);
          how += "u32@" + std::to_string(off) + " ";
        }
      } else {
        std::string s(b.begin(), b.end());
        mutate_bytes(s, rng, 1);
        b.assign(s.begin(), s.end());
        how += "bytes@" + std::to_string(at) + " ";
      }
    }
    // Mostly re-seal the checksum, so the parser gets past it to the fields behind it.
    if (below(rng, 10) < 8 && b.size() >= 16) {
      const std::uint64_t h = tables::detail::fnv1a64(b.data(), b.size() - 8);
      for (int i = 0; i < 8; ++i) b[b.size() - 8 + i] = static_cast<std::uint8_t>(h >> (8 * i));
      how += "resealed";
    }
    std::string error;
    const auto t = tables::BridgeTable::deserialize(b, &error);
    if (!t) {
      if (error.empty()) return {Outcome::bad, "nullopt without an error message; " + how};
      return {Outcome::rejected, ""};
    }
    if (const auto again = t->serialize(); again != b) {
      // A flag byte other than 0 or 1 reads as true and is written back as 1: reported to
      // core/tables (serialize(deserialize(b)) == b is its contract). Anything else is a finding.
      bool only_flags = again.size() == b.size();
      std::string diff;
      for (std::size_t k = 0; only_flags && k + 8 < b.size(); ++k)  // the checksum follows the bytes
        if (again[k] != b[k]) {
          only_flags = again[k] == 1 && b[k] > 1;
          if (diff.empty()) diff = " at byte " + std::to_string(k) + ": " + std::to_string(b[k]) + " -> " + std::to_string(again[k]);
        }
      if (only_flags)
        return {Outcome::known, "core/tables: a bool byte > 1 is accepted and written back as 1" + diff + "; " + how};
      return {Outcome::bad, "accepted blob does not round-trip" + diff + "; " + how};
    }
    const double lo = t->ustar_min(), hi = t->ustar_max(), rmax = t->r_max();
    if (!std::isfinite(lo) || !std::isfinite(hi) || !std::isfinite(rmax))
      return {Outcome::bad, "accepted table with a non-finite domain; " + how};
    for (int k = 0; k < 40; ++k) {
      const double r = 1 + (rmax - 1) * static_cast<double>(below(rng, 1000)) / 999.0;
      const double u = lo + (hi - lo) * static_cast<double>(below(rng, 1000)) / 999.0;
      const double d = 0.3 * static_cast<double>(below(rng, 1000)) / 999.0;
      const auto v = t->lookup(r, u, d);
      if (v.status == tables::LookupStatus::bridge) {
        for (double x : {v.fstar, v.vstar, v.delta1_rad, v.delta2_rad, v.sstar, v.pi_rr, v.pi_zz, v.dstar_rupture})
          if (!std::isfinite(x))
            return {Outcome::known,
                    "core/tables: a deserialized table answers a non-finite bridge value (a blob with a valid checksum "
                    "but non-finite node data is accepted); " + how};
      }
      const auto f = t->lookup_force(r, u, d);
      if (f.status == tables::LookupStatus::bridge && !std::isfinite(f.fstar))
        return {Outcome::known, "core/tables: lookup_force non-finite on a deserialized table; " + how};
    }
    return {Outcome::accepted, ""};
  }

 private:
  std::vector<std::uint8_t> blob_;
};

// ---- the spec JSON path ----

const std::vector<std::string>& spec_words() {
  static const std::vector<std::string> w{"dry",          "contacts_only",  "contacts_then_stretched", "all_admissible",
                                          "before_loading", "during_compaction", "soggy", "NaN", "1e999"};
  return w;
}

const char* kSeedSpecs[] = {
    R"({"scene": {"particles": 200, "seed": 3}, "triaxial": {"confining_pa": 20000, "max_axial_strain": 0.05}})",
    R"({"scene": {"particles": 300}, "fluid": {"menisci": "contacts_then_stretched", "theta_deg": 20,
        "suction_pa": 20000}, "triaxial": {"confining_pa": 10000, "wetting": "during_compaction"}})",
    R"({"scene": {"particles": 150, "psd": {"curve": [{"diameter_m": 2e-5, "passing_fraction": 0},
        {"diameter_m": 5e-5, "passing_fraction": 0.4}, {"diameter_m": 1e-4, "passing_fraction": 1}]}},
        "isotropic": {"pressure_pa": 5000}})",
    R"({"fluid": {"menisci": "all_admissible", "theta_deg": 40}, "swcc": {"suctions_pa": [1000, 5000, 20000],
        "pressure_pa": 10000}, "scene": {"particles": 250}})",
    R"({"scene": {"particles": 120, "material": {"young_pa": 1e8, "stiffness_ratio": 0.3, "friction_deg": 0,
        "local_damping": 0}}, "preparation": {"compaction_friction_deg": 0, "stress_tolerance": 0.02},
        "triaxial": {"max_axial_strain": 0.1}, "outputs": {"record_strain_interval": 0.005}, "threads": 2})",
};

class SpecJson final : public Target {
 public:
  Outcome run(std::uint64_t seed, std::uint64_t index) override {
    Rng rng = rng_for(seed, index);
    v1::ExperimentSpec m;
    const std::string base = kSeedSpecs[below(rng, std::size(kSeedSpecs))];
    if (!google::protobuf::util::JsonStringToMessage(base, &m).ok()) return {Outcome::bad, "seed spec does not parse"};
    mutate(m, rng, static_cast<int>(below(rng, 4)), spec_words());
    std::string json;
    (void)google::protobuf::util::MessageToJsonString(m, &json);
    if (below(rng, 4) == 0) mutate_bytes(json, rng, 1 + static_cast<int>(below(rng, 3)));
    // The path a spec file takes: JSON -> message -> defaults -> validate -> the worker's objects.
    v1::ExperimentSpec spec;
    if (!google::protobuf::util::JsonStringToMessage(json, &spec).ok()) return {Outcome::rejected, ""};
    const v1::ExperimentSpec d = server::with_defaults(spec);
    server::ExperimentLimits limits;
    limits.max_particles = 3000;  // bounds the cost of one input; the domain is core's either way
    const auto e = server::validate(d, limits);
    if (e) {
      if (e->field.empty() || e->message.rfind(e->field, 0) != 0)
        return {Outcome::bad, "error does not name its field: " + clip(e->message)};
      if (e->message.size() > 1000) return {Outcome::bad, "unbounded error message (" + std::to_string(e->message.size()) + " bytes)"};
      return {Outcome::rejected, ""};
    }
    namespace ex = pendular::experiments;
    try {
      const std::string kind = server::kind_of(d);
      if (kind == "triaxial") {
        const auto t = server::to_triaxial(d);
        ex::validate(t);
        (void)ex::dry_run(t);
      } else if (kind == "isotropic") {
        const auto t = server::to_isotropic(d);
        ex::validate(t);
        (void)ex::dry_run(t);
      } else {
        const auto t = server::to_swcc(d);
        ex::validate(t);
        (void)ex::dry_run(t);
      }
    } catch (const std::exception& x) {
      return {Outcome::bad, std::string("passed validation, failed in the worker: ") + x.what() + " | " + clip(json, 400)};
    }
    return {Outcome::accepted, ""};
  }
};

// ---- every RPC handler, through a real server ----

class Rpc final : public Target {
 public:
  ~Rpc() override {
    if (server_) server_->Shutdown(std::chrono::system_clock::now() + std::chrono::seconds(2));
    server_.reset();
    exp_.reset();
    tables_svc_.reset();
    queue_.reset();
    cache_.reset();
    store_.reset();
    std::error_code ec;
    if (!dir_.empty()) std::filesystem::remove_all(dir_, ec);
  }

  void setup() override {
    char tmpl[] = "/tmp/pendular-fuzz-XXXXXX";
    if (!::mkdtemp(tmpl)) throw std::runtime_error("mkdtemp failed");
    dir_ = tmpl;
    store_ = server::Store::open(dir_ + "/pendular.db");
    cache_ = std::make_unique<server::TableCache>(*store_, std::size_t{64} << 20, 1);
    queue_ = std::make_unique<server::JobQueue>(*store_, 0, cache_.get());  // never started: jobs stay queued
    server::ExperimentLimits limits;
    limits.max_particles = 3000;
    limits.max_queued_jobs = 300;
    exp_ = std::make_unique<server::ExperimentServiceImpl>(*store_, *queue_, limits);
    tables_svc_ = std::make_unique<server::TableServiceImpl>(*cache_, *store_, dir_);
    server::DaemonInfo info;
    info.version = "fuzz";
    info.data_dir = dir_;
    info.started = std::chrono::steady_clock::now();
    info_svc_ = std::make_unique<server::ServerServiceImpl>(info);
    grpc::ServerBuilder b;
    int port = 0;
    b.AddListeningPort("127.0.0.1:0", grpc::InsecureServerCredentials(), &port);
    b.RegisterService(info_svc_.get());
    b.RegisterService(&bridge_svc_);
    b.RegisterService(tables_svc_.get());
    b.RegisterService(exp_.get());
    server_ = b.BuildAndStart();
    if (!server_ || port == 0) throw std::runtime_error("in-process server did not start");
    auto ch = grpc::CreateChannel("127.0.0.1:" + std::to_string(port), grpc::InsecureChannelCredentials());
    info_ = v1::ServerService::NewStub(ch);
    bridge_ = v1::BridgeService::NewStub(ch);
    table_ = v1::TableService::NewStub(ch);
    jobs_ = v1::ExperimentService::NewStub(ch);
    // Fixtures: a cheap table, queued jobs, one job with results (completed through the store, as
    // a worker would), a campaign.
    v1::BuildTableRequest bt;
    auto* ts = bt.mutable_spec();
    const auto small = small_table_spec();
    ts->set_theta_deg(small.theta_deg);
    ts->set_rmin_m(small.rmin_m);
    ts->set_rmax_m(small.rmax_m);
    ts->add_suctions_pa(small.suctions_pa[0]);
    ts->set_rel_accuracy(small.rel_accuracy);
    grpc::ClientContext c1;
    auto reader = table_->BuildTable(&c1, bt);
    v1::BuildTableEvent ev;
    while (reader->Read(&ev))
      if (ev.has_done()) words_.push_back(ev.done().id());
    if (!reader->Finish().ok()) throw std::runtime_error("fixture table build failed");
    for (const char* spec : kSeedSpecs) {
      v1::SubmitExperimentRequest r;
      (void)google::protobuf::util::JsonStringToMessage(spec, r.mutable_spec());
      v1::SubmitExperimentResponse resp;
      grpc::ClientContext c;
      if (jobs_->SubmitExperiment(&c, r, &resp).ok()) words_.push_back(resp.id());
    }
    if (auto j = store_->claim_next_job()) {
      v1::ResultSummary sum;
      sum.set_particles(200);
      sum.set_peak_q_pa(3e4);
      std::vector<std::string> rows;
      for (int k = 0; k < 30; ++k) {
        v1::SeriesRow row;
        row.set_step(k);
        row.set_axial_strain(0.001 * k);
        rows.push_back(row.SerializeAsString());
      }
      store_->complete_job(j->id, sum.SerializeAsString(), rows);
    }
    v1::SubmitCampaignRequest cr;
    (void)google::protobuf::util::JsonStringToMessage(kSeedSpecs[0], cr.mutable_campaign()->mutable_base());
    cr.mutable_campaign()->add_confining_pa(1e4);
    cr.mutable_campaign()->add_confining_pa(2e4);
    v1::SubmitCampaignResponse cresp;
    grpc::ClientContext c2;
    if (jobs_->SubmitCampaign(&c2, cr, &cresp).ok()) words_.push_back(cresp.campaign_id());
    for (const char* w : {"", "j-000000000000", "c-000000000000", "queued", "running", "succeeded", "failed",
                          "cancelled", "csv", "yade", "fast", "reference", "42", "-1", "999999999999999999999"})
      words_.push_back(w);
    for (const auto& w : spec_words()) words_.push_back(w);
  }

  Outcome run(std::uint64_t seed, std::uint64_t index) override {
    Rng rng = rng_for(seed, index);
    const int edits = static_cast<int>(below(rng, 5));
    switch (below(rng, 17)) {
      case 0: return unary<v1::ServerInfoRequest, v1::ServerInfoResponse>(rng, edits, "ServerInfo", &v1::ServerService::Stub::ServerInfo, info_.get());
      case 1: return bridge<v1::SolveBridgeRequest, v1::SolveBridgeResponse>(rng, edits, "Solve", &v1::BridgeService::Stub::Solve);
      case 2: return bridge<v1::AtDistanceRequest, v1::AtDistanceResponse>(rng, edits, "AtDistance", &v1::BridgeService::Stub::AtDistance);
      case 3: return bridge<v1::RuptureRequest, v1::RuptureResponse>(rng, edits, "Rupture", &v1::BridgeService::Stub::Rupture);
      case 4: return bridge<v1::SweepRequest, v1::SweepResponse>(rng, edits, "Sweep", &v1::BridgeService::Stub::Sweep);
      case 5: return bridge<v1::CompareRequest, v1::CompareResponse>(rng, edits, "Compare", &v1::BridgeService::Stub::Compare);
      case 6: return build_table(rng, edits);
      case 7: return unary<v1::ListTablesRequest, v1::ListTablesResponse>(rng, edits, "ListTables", &v1::TableService::Stub::ListTables, table_.get());
      case 8: return query_table(rng, edits);
      case 9: return export_table(rng, edits);
      case 10: return submit(rng, edits);
      case 11: return submit_campaign(rng, edits);
      case 12: return unary<v1::GetJobRequest, v1::Job>(rng, edits, "GetJob", &v1::ExperimentService::Stub::GetJob, jobs_.get());
      case 13: return unary<v1::ListJobsRequest, v1::ListJobsResponse>(rng, edits, "ListJobs", &v1::ExperimentService::Stub::ListJobs, jobs_.get());
      case 14: return watch(rng, edits);
      case 15:
        return below(rng, 2) ? unary<v1::CancelJobRequest, v1::Job>(rng, edits, "CancelJob", &v1::ExperimentService::Stub::CancelJob, jobs_.get())
                             : unary<v1::GetResultsRequest, v1::GetResultsResponse>(rng, edits, "GetResults", &v1::ExperimentService::Stub::GetResults, jobs_.get());
      default:
        return unary<v1::GetCampaignSummaryRequest, v1::CampaignSummary>(rng, edits, "GetCampaignSummary", &v1::ExperimentService::Stub::GetCampaignSummary, jobs_.get());
    }
  }

 private:
  static constexpr int kCallDeadlineS = 20;

  void fill_id(google::protobuf::Message& m, Rng& rng) {
    const auto* f = m.GetDescriptor()->FindFieldByName("id");
    if (f && f->cpp_type() == google::protobuf::FieldDescriptor::CPPTYPE_STRING && !words_.empty())
      m.GetReflection()->SetString(&m, f, words_[below(rng, words_.size())]);
  }

  Outcome judge(const std::string& rpc, const grpc::Status& st, const google::protobuf::Message& req,
                const google::protobuf::Message* resp) {
    const auto code = st.error_code();
    std::string reqtext = req.ShortDebugString();
    if (code == grpc::StatusCode::OK) {
      if (resp && has_nan(*resp)) return {Outcome::bad, rpc + ": OK answer holds a NaN | " + clip(reqtext)};
      return {Outcome::accepted, ""};
    }
    if (code == grpc::StatusCode::INTERNAL || code == grpc::StatusCode::UNKNOWN) {
      const std::string what = rpc + ": " + (code == grpc::StatusCode::INTERNAL ? "INTERNAL " : "UNKNOWN ") +
                               clip(st.error_message(), 200) + " | " + clip(reqtext);
      // Reported to core/tables (issue 13, item 6): builds of unsupported geometry fail inside the builder.
      if (rpc == "BuildTable" && st.error_message().find("table build failed") != std::string::npos)
        return {Outcome::known, "core/tables (issue 13 item 6): " + what};
      // Reported to core/tables: export_yade's ExportResult does not say an input fault (a u* range
      // where a distance group would be empty) from an I/O failure, so the service answers INTERNAL.
      if (rpc == "ExportTable" && st.error_message().find("Yade cannot read an empty group") != std::string::npos)
        return {Outcome::known, "core/tables export_yade (issue 13): " + what};
      return {Outcome::bad, what};
    }
    if (code == grpc::StatusCode::DEADLINE_EXCEEDED)
      return {Outcome::bad, rpc + ": no answer within " + std::to_string(kCallDeadlineS) + " s | " + clip(reqtext)};
    if (st.error_message().size() > 4096)
      return {Outcome::bad, rpc + ": unbounded error message (" + std::to_string(st.error_message().size()) + " bytes)"};
    return {Outcome::rejected, ""};
  }

  std::unique_ptr<grpc::ClientContext> ctx(int seconds = kCallDeadlineS) {
    auto c = std::make_unique<grpc::ClientContext>();
    c->set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(seconds));
    return c;
  }

  template <class Req, class Resp, class Stub>
  Outcome unary(Rng& rng, int edits, const char* name,
                grpc::Status (Stub::*call)(grpc::ClientContext*, const Req&, Resp*), Stub* stub) {
    Req req;
    if (below(rng, 3)) fill_id(req, rng);
    mutate(req, rng, edits, words_);
    Resp resp;
    auto c = ctx();
    const grpc::Status st = (stub->*call)(c.get(), req, &resp);
    return judge(name, st, req, &resp);
  }

  // Bridge requests from a valid one; the cost of a valid request is kept bounded (a reference
  // solve with a fine dz, a 100,000-point sweep are legitimately slow: the bench measures those).
  template <class Req, class Resp>
  Outcome bridge(Rng& rng, int edits, const char* name,
                 grpc::Status (v1::BridgeService::Stub::*call)(grpc::ClientContext*, const Req&, Resp*)) {
    Req req;
    const auto* d = req.GetDescriptor();
    const auto* r = req.GetReflection();
    if (const auto* f = d->FindFieldByName("conditions")) {  // a valid pair first
      auto* cond = static_cast<v1::BridgeConditions*>(r->MutableMessage(&req, f));
      cond->set_theta_deg(20);
      if (below(rng, 2)) {
        cond->mutable_dimensionless()->set_r(1.5);
        cond->mutable_dimensionless()->set_ustar(10);
      } else {
        cond->mutable_dimensional()->set_r1_m(3e-5);
        cond->mutable_dimensional()->set_r2_m(4e-5);
        cond->mutable_dimensional()->set_suction_pa(2e4);
      }
    }
    for (const auto& [field, value] : std::map<std::string, double>{
             {"delta1_deg", 10}, {"distance", 0.05}, {"theta_deg", 20}, {"r", 1.5}, {"volume", 0.01}})
      if (const auto* f = d->FindFieldByName(field); f && f->cpp_type() == google::protobuf::FieldDescriptor::CPPTYPE_DOUBLE)
        r->SetDouble(&req, f, value);
    mutate(req, rng, edits, words_);
    if (auto* f = req.GetDescriptor()->FindFieldByName("solver")) {
      auto* s = static_cast<v1::SolverSettings*>(req.GetReflection()->MutableMessage(&req, f));
      if (s->method() == "reference" && !(s->dz() >= 1e-4)) s->set_dz(1e-3);
    }
    if (auto* f = req.GetDescriptor()->FindFieldByName("points"))
      if (req.GetReflection()->GetInt32(req, f) > 200) req.GetReflection()->SetInt32(&req, f, 200);
    Resp resp;
    auto c = ctx();
    v1::BridgeService::Stub* stub = bridge_.get();
    const grpc::Status st = (stub->*call)(c.get(), req, &resp);
    return judge(name, st, req, &resp);
  }

  Outcome build_table(Rng& rng, int edits) {
    v1::BuildTableRequest req;
    auto* s = req.mutable_spec();
    const auto small = small_table_spec();
    s->set_theta_deg(small.theta_deg);
    s->set_rmin_m(small.rmin_m);
    s->set_rmax_m(small.rmax_m);
    s->add_suctions_pa(small.suctions_pa[0]);
    s->set_rel_accuracy(small.rel_accuracy);
    mutate(req, rng, 1 + edits, words_);
    // A valid spec builds: keep such builds cheap (coarse accuracy, narrow grading, few suctions);
    // the tables bench measures the expensive ones.
    const tables::TableSpec core = server::from_proto(req.spec());
    if (!tables::validate(core)) {
      if (core.rel_accuracy < 0.05) s->set_rel_accuracy(0.05);
      if (core.rmax_m > 1.5 * core.rmin_m) s->set_rmax_m(1.5 * core.rmin_m);
      while (s->suctions_pa_size() > 2) s->mutable_suctions_pa()->RemoveLast();
    }
    auto c = ctx(60);
    auto reader = table_->BuildTable(c.get(), req);
    v1::BuildTableEvent ev;
    bool nan = false;
    while (reader->Read(&ev)) nan = nan || has_nan(ev);
    const grpc::Status st = reader->Finish();
    if (st.ok() && nan) return {Outcome::bad, "BuildTable: NaN in an event | " + clip(req.ShortDebugString())};
    return judge("BuildTable", st, req, nullptr);
  }

  Outcome query_table(Rng& rng, int edits) {
    v1::QueryTableRequest req;
    req.set_id(words_.front());
    req.set_r(1.1);
    req.set_ustar(18);
    req.set_distance(0.01);
    mutate(req, rng, edits, words_);
    v1::QueryTableResponse resp;
    auto c = ctx();
    return judge("QueryTable", table_->QueryTable(c.get(), req, &resp), req, &resp);
  }

  Outcome export_table(Rng& rng, int edits) {
    v1::ExportTableRequest req;
    req.set_id(words_.front());
    req.set_format(below(rng, 2) ? "csv" : "yade");
    req.set_ustar_points(5);
    req.set_distance_points(5);
    mutate(req, rng, edits, words_);
    // Direct solves per exported row: keep a valid export small (the command's cost is the rows').
    if (req.ustar_points() == 0 || req.ustar_points() > 20) req.set_ustar_points(5);
    if (req.distance_points() == 0 || req.distance_points() > 20) req.set_distance_points(5);
    v1::ExportTableResponse resp;
    auto c = ctx(60);
    return judge("ExportTable", table_->ExportTable(c.get(), req, &resp), req, &resp);
  }

  Outcome submit(Rng& rng, int edits) {
    v1::SubmitExperimentRequest req;
    (void)google::protobuf::util::JsonStringToMessage(kSeedSpecs[below(rng, std::size(kSeedSpecs))], req.mutable_spec());
    mutate(*req.mutable_spec(), rng, edits, spec_words());
    if (below(rng, 4) == 0) mutate(req, rng, 1, words_);
    v1::SubmitExperimentResponse resp;
    auto c = ctx();
    const grpc::Status st = jobs_->SubmitExperiment(c.get(), req, &resp);
    if (st.ok() && words_.size() < 200) words_.push_back(resp.id());
    return judge("SubmitExperiment", st, req, &resp);
  }

  Outcome submit_campaign(Rng& rng, int edits) {
    v1::SubmitCampaignRequest req;
    (void)google::protobuf::util::JsonStringToMessage(kSeedSpecs[below(rng, 2)], req.mutable_campaign()->mutable_base());
    req.mutable_campaign()->add_theta_deg(0);
    req.mutable_campaign()->add_confining_pa(1e4);
    mutate(*req.mutable_campaign(), rng, edits, spec_words());
    v1::SubmitCampaignResponse resp;
    auto c = ctx();
    const grpc::Status st = jobs_->SubmitCampaign(c.get(), req, &resp);
    if (st.ok() && words_.size() < 200) words_.push_back(resp.campaign_id());
    return judge("SubmitCampaign", st, req, &resp);
  }

  // A stream: its first message (a job's current state) must come at once; then it is cancelled.
  Outcome watch(Rng& rng, int edits) {
    v1::WatchJobRequest req;
    fill_id(req, rng);
    mutate(req, rng, edits, words_);
    auto c = ctx(5);
    auto reader = jobs_->WatchJob(c.get(), req);
    v1::JobProgress p;
    const bool got = reader->Read(&p);
    if (got) c->TryCancel();
    const grpc::Status st = reader->Finish();
    if (got) {
      if (has_nan(p)) return {Outcome::bad, "WatchJob: NaN in progress | " + clip(req.ShortDebugString())};
      return {Outcome::accepted, ""};
    }
    return judge("WatchJob", st, req, nullptr);
  }

  std::string dir_;
  std::unique_ptr<server::Store> store_;
  std::unique_ptr<server::TableCache> cache_;
  std::unique_ptr<server::JobQueue> queue_;
  std::unique_ptr<server::ExperimentServiceImpl> exp_;
  std::unique_ptr<server::TableServiceImpl> tables_svc_;
  std::unique_ptr<server::ServerServiceImpl> info_svc_;
  server::BridgeServiceImpl bridge_svc_;
  std::unique_ptr<grpc::Server> server_;
  std::unique_ptr<v1::ServerService::Stub> info_;
  std::unique_ptr<v1::BridgeService::Stub> bridge_;
  std::unique_ptr<v1::TableService::Stub> table_;
  std::unique_ptr<v1::ExperimentService::Stub> jobs_;
  std::vector<std::string> words_;  // known ids first (the fixture table's id is words_.front())
};

}  // namespace

std::unique_ptr<Target> make_table_deserialize_target() { return std::make_unique<TableDeserialize>(); }
std::unique_ptr<Target> make_spec_json_target() { return std::make_unique<SpecJson>(); }
std::unique_ptr<Target> make_rpc_target() { return std::make_unique<Rpc>(); }

}  // namespace pendular::fuzz
