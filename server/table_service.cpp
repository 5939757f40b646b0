#include "table_service.h"
#include "format.h"
#include "store_status.h"
#include "tables/derived.h"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <tuple>

namespace pendular::server {

namespace v1 = pendular::v1;

tables::TableSpec from_proto(const v1::TableSpec& p) {
  tables::TableSpec s;
  s.theta_deg = p.theta_deg();
  s.rmin_m = p.rmin_m();
  s.rmax_m = p.rmax_m();
  s.suctions_pa.assign(p.suctions_pa().begin(), p.suctions_pa().end());
  s.gamma_n_per_m = p.gamma_n_per_m() == 0 ? 0.073 : p.gamma_n_per_m();
  s.rel_accuracy = p.rel_accuracy() == 0 ? 1e-4 : p.rel_accuracy();
  s.blanket = p.blanket();
  return s;
}

namespace {

grpc::Status invalid(const std::string& msg) { return {grpc::StatusCode::INVALID_ARGUMENT, msg}; }

grpc::Status not_found(const std::string& id) {
  return {grpc::StatusCode::NOT_FOUND,
          "no usable table " + id + " (see `pendular table list`; build it with `pendular table build`)"};
}


}  // namespace

grpc::Status TableServiceImpl::BuildTable(grpc::ServerContext* ctx, const v1::BuildTableRequest* req,
                                          grpc::ServerWriter<v1::BuildTableEvent>* writer) {
  const tables::TableSpec spec = from_proto(req->spec());
  if (auto e = tables::validate(spec)) return invalid("spec." + e->message);
  // Progress comes from one build thread at a time; forward at most every 1 %.
  std::mutex mu;
  double last = -1;
  auto progress = [&](double f) {
    std::lock_guard<std::mutex> g(mu);
    if (f - last < 0.01 && f < 1.0) return;
    last = f;
    if (ctx->IsCancelled()) return;
    v1::BuildTableEvent ev;
    ev.set_progress(f);
    writer->Write(ev);
  };
  CachedTable got;
  try {
    got = cache_.get_or_build(spec, progress);
  } catch (const TableBuildError& e) {
    switch (e.failure()) {
      case tables::BuildFailure::invalid_input: return invalid("spec." + std::string(e.what()));
      case tables::BuildFailure::target_not_met:
        return {grpc::StatusCode::FAILED_PRECONDITION, "spec." + std::string(e.what())};
      default: return {grpc::StatusCode::INTERNAL, std::string("table build failed: ") + e.what()};
    }
  } catch (const std::exception& e) {
    return {grpc::StatusCode::INTERNAL, std::string("table build failed: ") + e.what()};
  }
  v1::BuildTableEvent ev;
  auto* done = ev.mutable_done();
  done->set_id(got.id);
  done->set_nodes(static_cast<std::int32_t>(got.table->nodes()));
  done->set_build_s(got.build_s);
  done->set_max_rel_err(got.table->stats().max_rel_err);
  done->set_cached(got.source != TableSource::built);
  ev.set_source(to_string(got.source));
  std::lock_guard<std::mutex> g(mu);
  writer->Write(ev);
  return grpc::Status::OK;
}

grpc::Status TableServiceImpl::ListTables(grpc::ServerContext*, const v1::ListTablesRequest*,
                                          v1::ListTablesResponse* resp) {
  return guarded("ListTables", scratch_dir_, [&] { return list_tables(resp); });
}

grpc::Status TableServiceImpl::list_tables(v1::ListTablesResponse* resp) {
  for (const auto& row : store_.list_tables()) {
    auto* t = resp->add_tables();
    t->set_id(row.id);
    t->set_nodes(static_cast<std::int32_t>(row.nodes));
    t->set_build_s(row.build_s);
    t->set_max_rel_err(row.max_rel_err);
    t->set_blob_bytes(static_cast<std::int32_t>(row.blob_bytes));
    t->set_created_at(row.created_at);
    t->set_spec(row.spec);
    t->set_in_memory(cache_.in_memory(row.id));
  }
  return grpc::Status::OK;
}

grpc::Status TableServiceImpl::QueryTable(grpc::ServerContext*, const v1::QueryTableRequest* req,
                                          v1::QueryTableResponse* resp) {
  if (!std::isfinite(req->r()) || req->r() < 1) return invalid("r must be in [1, inf), got " + format_number(req->r()));
  if (!std::isfinite(req->ustar()) || req->ustar() < 0)
    return invalid("ustar must be in [0, inf), got " + format_number(req->ustar()));
  if (!std::isfinite(req->distance())) return invalid("distance must be finite, got " + format_number(req->distance()));
  auto got = cache_.find(req->id());
  if (!got) return not_found(req->id());
  const auto& table = *got->table;
  if (auto e = table.domain_error(req->r(), req->ustar())) return invalid(*e);
  const auto v = table.lookup(req->r(), req->ustar(), req->distance());
  resp->set_rupture_distance(v.dstar_rupture);
  resp->set_status(tables::to_string(v.status));
  if (!v.exists) {
    resp->set_exists(false);
    return grpc::Status::OK;
  }
  resp->set_exists(true);
  const double theta = table.spec().theta_deg * M_PI / 180.0;
  const double r = req->r(), u = req->ustar();
  auto* b = resp->mutable_bridge();
  b->set_r(r);
  b->set_theta_deg(table.spec().theta_deg);
  b->set_ustar(u);
  b->set_delta1_deg(v.delta1_rad * 180.0 / M_PI);
  b->set_delta2_deg(v.delta2_rad * 180.0 / M_PI);
  b->set_distance(std::max(req->distance(), 0.0));
  b->set_volume(v.vstar);
  b->set_force(v.fstar);
  b->set_surface(v.sstar);
  b->set_pi_rr(v.pi_rr);
  b->set_pi_zz(v.pi_zz);
  b->set_energy(tables::free_energy_star(r, theta, u, v));
  b->set_neck_radius(tables::neck_radius_star(u, v.fstar));
  b->set_physical(true);
  b->set_method("table");
  b->set_stable(true);
  b->set_error_bound(v.error_bound);
  return grpc::Status::OK;
}

grpc::Status TableServiceImpl::ExportTable(grpc::ServerContext*, const v1::ExportTableRequest* req,
                                           v1::ExportTableResponse* resp) {
  if (req->format() != "csv" && req->format() != "yade")
    return invalid("format must be csv or yade, got '" + req->format() + "'");
  auto got = cache_.find(req->id());
  if (!got) return not_found(req->id());
  const auto& table = *got->table;

  char tmpl[4096];
  std::snprintf(tmpl, sizeof tmpl, "%s/export-XXXXXX", scratch_dir_.c_str());
  if (!::mkdtemp(tmpl)) return {grpc::StatusCode::INTERNAL, "cannot create a scratch directory in " + scratch_dir_};
  const std::string dir = tmpl;
  struct Cleanup {
    std::string d;
    ~Cleanup() {
      std::error_code ec;
      std::filesystem::remove_all(d, ec);
    }
  } cleanup{dir};

  tables::ExportResult res;
  const bool default_range = req->ustar_min() == 0 && req->ustar_max() == 0;
  if (req->format() == "csv") {
    res = tables::export_csv(table, dir);
  } else {
    double lo = req->ustar_min(), hi = req->ustar_max();
    // Yade gives V = F = 0 beyond its files' last uc* row: the default covers the scene's range
    // with a margin, so that its largest pair is never at the edge.
    if (default_range) std::tie(lo, hi) = tables::yade_default_ustar_range(table);
    const int nu = req->ustar_points() == 0 ? 101 : req->ustar_points();
    const int nd = req->distance_points() == 0 ? 50 : req->distance_points();
    if (!std::isfinite(lo) || !std::isfinite(hi) || lo < 0 || hi <= lo || hi > 2e4)
      return invalid("ustar_min and ustar_max must satisfy 0 <= ustar_min < ustar_max <= 20000, got " + format_number(lo) +
                     " and " + format_number(hi));
    if (nu < 2 || nu > 2000) return invalid("ustar_points must be in [2, 2000], got " + std::to_string(nu));
    if (nd < 2 || nd > 2000) return invalid("distance_points must be in [2, 2000], got " + std::to_string(nd));
    if (static_cast<long long>(nu) * nd > 200000)
      return {grpc::StatusCode::RESOURCE_EXHAUSTED,
              "ustar_points * distance_points must be at most 200000 rows per file, got " +
                  std::to_string(static_cast<long long>(nu) * nd)};
    res = tables::export_yade(table, dir, lo, hi, nu, nd);
  }
  if (!res.ok) {
    if (res.field.empty()) return {grpc::StatusCode::INTERNAL, "export failed: " + res.error};
    // An empty Yade group: with the table's own range it is the scene's (FAILED_PRECONDITION),
    // with a requested range that range's (INVALID_ARGUMENT).
    if (res.field == "ustar_min" && default_range)
      return {grpc::StatusCode::FAILED_PRECONDITION,
              "the table's suction range cannot be exported to Yade: " + res.error +
                  " (Yade's files cannot say that a ratio has no admissible contact bridge at some "
                  "suctions; a range from there up exports, but no longer covers this scene's pairs below it)"};
    const std::string field = res.field == "n_ustar" ? "ustar_points" : res.field == "n_distances" ? "distance_points" : res.field;
    return invalid(field + ": " + res.error);
  }
  if (req->format() == "yade") {
    resp->set_ustar_min(res.ustar_min);
    resp->set_ustar_max(res.ustar_max);
    resp->set_table_ustar_min(table.ustar_min());
    resp->set_table_ustar_max(table.ustar_max());
  }
  for (const auto& path : res.files) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    auto* f = resp->add_files();
    f->set_name(std::filesystem::path(path).filename().string());
    f->set_content(s.str());
  }
  return grpc::Status::OK;
}

}  // namespace pendular::server
