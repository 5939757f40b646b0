#include "bridge_service.h"

#include <cmath>

#include "bridge/bridge.h"
#include "bridge_convert.h"
#include "format.h"

namespace pendular::server {

namespace v1 = pendular::v1;
using bridge::InputError;

namespace {


grpc::Status invalid(const InputError& e) { return {grpc::StatusCode::INVALID_ARGUMENT, e.message}; }

// Core names its fields by the paper's symbols; requests name them as the
// proto does. Re-label the error without changing the range it states.
InputError relabel(const InputError& e, const std::string& field) {
  auto pos = e.message.find(" must");
  return {field, field + (pos == std::string::npos ? ": " + e.message : e.message.substr(pos))};
}

// The step bound keeps a reference solve to seconds: below it a single
// request could hold a server thread for minutes.
constexpr double kMinServedDz = 2e-7;

std::optional<InputError> solver_options(const v1::SolverSettings& s, bridge::SolveOptions& o, std::string& name) {
  name = s.method().empty() ? "fast" : s.method();
  if (name == "fast") {
    o.method = bridge::Method::fast;
  } else if (name == "reference") {
    o.method = bridge::Method::reference;
  } else {
    return InputError{"solver.method", "solver.method must be fast or reference, got '" + s.method() + "'"};
  }
  if (s.dz() != 0) o.dz = s.dz();
  if (!std::isfinite(o.dz) || o.dz < kMinServedDz || o.dz > 0.1)
    return InputError{"solver.dz", "solver.dz must be in [2e-07, 0.1], got " + format_number(s.dz())};
  return std::nullopt;
}

grpc::Status failed(const std::string& what, const std::string& message) {
  return {grpc::StatusCode::FAILED_PRECONDITION, what + ": " + message};
}

}  // namespace

grpc::Status BridgeServiceImpl::Solve(grpc::ServerContext*, const v1::SolveBridgeRequest* req,
                                      v1::SolveBridgeResponse* resp) {
  Resolved res;
  if (auto e = resolve(req->conditions(), "conditions", res)) return invalid(*e);
  if (auto e = bridge::validate_delta1_deg(req->delta1_deg(), res.theta_deg)) return invalid(*e);
  bridge::SolveOptions opts;
  std::string method;
  if (auto e = solver_options(req->solver(), opts, method)) return invalid(*e);
  const auto s = bridge::solve(res.r, res.theta_deg, res.ustar, req->delta1_deg(), opts);
  if (s.status == bridge::Status::invalid_input) return invalid(InputError{s.field, s.message});
  to_proto(s, res, method, resp->mutable_bridge());
  to_proto(s, resp->mutable_geometry());
  return grpc::Status::OK;
}

grpc::Status BridgeServiceImpl::AtDistance(grpc::ServerContext*, const v1::AtDistanceRequest* req,
                                           v1::AtDistanceResponse* resp) {
  Resolved res;
  if (auto e = resolve(req->conditions(), "conditions", res)) return invalid(*e);
  double dstar = req->distance();
  if (res.dimensional && req->distance_m() != 0) dstar = req->distance_m() / res.r2_m;
  if (auto e = bridge::validate_dstar(dstar))
    return invalid(relabel(*e, res.dimensional && req->distance_m() != 0 ? "distance_m / r2_m" : "distance"));
  const auto a = bridge::at_distance(res.r, res.theta_deg, res.ustar, dstar);
  switch (a.status) {
    case bridge::Status::ok:
      resp->set_exists(true);
      resp->set_rupture_distance(a.dstar_rupture);
      to_proto(a.bridge, res, "fast", resp->mutable_bridge());
      resp->mutable_bridge()->set_stable(true);
      to_proto(a.bridge, resp->mutable_geometry());
      return grpc::Status::OK;
    case bridge::Status::no_bridge:
      resp->set_exists(false);
      resp->set_rupture_distance(a.dstar_rupture);
      resp->set_message(a.message);
      return grpc::Status::OK;
    case bridge::Status::invalid_input:
      return invalid(InputError{a.field, a.message});
    default:
      return failed("no solution", a.message);
  }
}

grpc::Status BridgeServiceImpl::Rupture(grpc::ServerContext*, const v1::RuptureRequest* req,
                                        v1::RuptureResponse* resp) {
  Resolved res;
  if (auto e = resolve(req->conditions(), "conditions", res)) return invalid(*e);
  const auto r = bridge::rupture(res.r, res.theta_deg, res.ustar);
  if (r.status == bridge::Status::invalid_input) return invalid(InputError{r.field, r.message});
  if (r.status != bridge::Status::ok) return failed("no physical bridge", r.message);
  resp->mutable_rupture()->set_rupture_distance(r.dstar_rupture);
  resp->mutable_rupture()->set_delta1_deg(r.delta1_rupture_rad * 180.0 / M_PI);
  if (res.dimensional) resp->mutable_rupture()->set_rupture_distance_m(r.dstar_rupture * res.r2_m);
  to_proto(r.bridge, res, "fast", resp->mutable_bridge());
  return grpc::Status::OK;
}

grpc::Status BridgeServiceImpl::Sweep(grpc::ServerContext*, const v1::SweepRequest* req, v1::SweepResponse* resp) {
  Resolved res;
  if (auto e = resolve(req->conditions(), "conditions", res)) return invalid(*e);
  const int n = req->points() == 0 ? 50 : req->points();
  if (auto e = bridge::validate_n(n)) return invalid(relabel(*e, "points"));
  const auto sw = bridge::sweep(res.r, res.theta_deg, res.ustar, n);
  if (sw.status == bridge::Status::invalid_input) return invalid(InputError{sw.field, sw.message});
  resp->set_rupture_distance(sw.dstar_rupture);
  resp->set_delta1_rupture_deg(sw.delta1_rupture_rad * 180.0 / M_PI);
  for (const auto& p : sw.points) {
    auto* b = resp->add_points();
    to_proto(p.bridge, res, "fast", b);
    // Sweep labels say non-physical with a hyphen, as a reader writes it.
    std::string label = bridge::to_string(p.label);
    for (char& c : label)
      if (c == '_') c = '-';
    b->set_label(label);
    if (p.label == bridge::Stability::stable || p.label == bridge::Stability::unstable)
      b->set_stable(p.label == bridge::Stability::stable);
  }
  return grpc::Status::OK;
}

grpc::Status BridgeServiceImpl::Compare(grpc::ServerContext*, const v1::CompareRequest* req,
                                        v1::CompareResponse* resp) {
  if (auto e = bridge::validate_theta_deg(req->theta_deg())) return invalid(*e);
  if (auto e = bridge::validate_r(req->r())) return invalid(*e);
  if (auto e = bridge::validate_vstar(req->volume())) return invalid(relabel(*e, "volume"));
  if (auto e = bridge::validate_dstar(req->distance())) return invalid(relabel(*e, "distance"));
  const auto c = bridge::compare(req->r(), req->theta_deg(), req->volume(), req->distance());
  if (c.status == bridge::Status::invalid_input) return invalid(InputError{c.field, c.message});
  if (c.status != bridge::Status::ok) return failed("no stable bridge with that volume at that distance", c.message);
  resp->set_ustar(c.ustar);
  Resolved res;
  res.theta_deg = req->theta_deg();
  to_proto(c.bridge, res, "fast", resp->mutable_bridge());
  resp->mutable_bridge()->set_stable(true);
  for (const auto& m : c.models) {
    auto* out = resp->add_models();
    out->set_model(m.model);
    out->set_force(m.fstar);
    out->set_rel_err(m.rel_err);
    out->set_in_validity_range(m.in_validity_range);
    out->set_validity(m.validity);
  }
  return grpc::Status::OK;
}

}  // namespace pendular::server
