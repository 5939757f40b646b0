#include "io/vtk_frame.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "dem/law/law_eval.h"
#if PENDULAR_IO_WET
#include "capillary/capillary_pair.h"
#endif

namespace pendular::io {
namespace {

DataArray array(const char* name, DataArray::Type t, int components = 1) {
  DataArray a;
  a.name = name;
  a.type = t;
  a.components = components;
  return a;
}

void push3(std::vector<double>& v, const Eigen::Vector3d& x) {
  v.push_back(x.x());
  v.push_back(x.y());
  v.push_back(x.z());
}

std::vector<DataArray> field_data(const FrameInfo& info, const dem::Scene& scene) {
  std::vector<DataArray> f;
  DataArray t = array("TimeValue", DataArray::Type::Float64);  // the name ParaView reads as time
  t.f64 = {info.time_s};
  f.push_back(std::move(t));
  DataArray step = array("step", DataArray::Type::Int64);
  step.i64 = {info.step};
  f.push_back(std::move(step));
  DataArray strain = array("strain", DataArray::Type::Float64);
  strain.f64 = {info.strain};
  f.push_back(std::move(strain));
  DataArray suction = array("suction_pa", DataArray::Type::Float64);
  suction.f64 = {info.suction_pa};
  f.push_back(std::move(suction));
  DataArray h = array("cell_matrix_m", DataArray::Type::Float64, 9);  // columns are the edge vectors
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) h.f64.push_back(scene.cell().h()(r, c));
  f.push_back(std::move(h));
  return f;
}

// A line piece's two end points, one line cell.
void add_line(UnstructuredPiece& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const auto first = static_cast<std::int64_t>(p.points.size() / 3);
  push3(p.points, a);
  push3(p.points, b);
  p.connectivity.push_back(first);
  p.connectivity.push_back(first + 1);
  p.offsets.push_back(static_cast<std::int64_t>(p.connectivity.size()));
  p.types.push_back(kVtkLine);
}

UnstructuredPiece cell_piece(const Eigen::Matrix3d& h) {
  UnstructuredPiece p;
  const auto corner = [&](int a, int b, int c) { return Eigen::Vector3d(h * Eigen::Vector3d(a, b, c)); };
  for (int a = 0; a <= 1; ++a)
    for (int b = 0; b <= 1; ++b) {
      add_line(p, corner(0, a, b), corner(1, a, b));
      add_line(p, corner(a, 0, b), corner(a, 1, b));
      add_line(p, corner(a, b, 0), corner(a, b, 1));
    }
  return p;
}

}  // namespace

FramePieces frame_pieces(const dem::Scene& scene, const FrameInfo& info) {
  const dem::Particles& P = scene.particles();
  const dem::PairList& pl = scene.pair_list();
  const Eigen::Matrix3d& h = scene.cell().h();
  const Eigen::Matrix3d& hinv = scene.cell().h_inverse();
  const Eigen::Matrix3d& L = scene.cell().velocity_gradient();
  const std::size_t n = P.size();
  FramePieces out;

  // Wrapped centres.
  std::vector<Eigen::Vector3d> x(n);
  for (std::size_t i = 0; i < n; ++i) {
    Eigen::Vector3d s = hinv * Eigen::Vector3d(P.x[i], P.y[i], P.z[i]);
    for (int k = 0; k < 3; ++k) s[k] -= std::floor(s[k]);
    x[i] = h * s;
  }

  const dem::SceneSettings& set = scene.settings();
  std::vector<std::int32_t> coordination(n, 0), menisci(n, 0);

  UnstructuredPiece& C = out.contacts;
  DataArray c_ids = array("ids", DataArray::Type::UInt32, 2), c_overlap = array("overlap", DataArray::Type::Float64),
            c_fn = array("normal_force", DataArray::Type::Float64),
            c_ft = array("tangential_force", DataArray::Type::Float64, 3),
            c_ftm = array("tangential_force_magnitude", DataArray::Type::Float64),
            c_f = array("force", DataArray::Type::Float64, 3);

  UnstructuredPiece& M = out.menisci;
  DataArray m_ids = array("ids", DataArray::Type::UInt32, 2), m_f = array("capillary_force", DataArray::Type::Float64),
            m_v = array("liquid_volume", DataArray::Type::Float64), m_d1 = array("delta1_deg", DataArray::Type::Float64),
            m_d2 = array("delta2_deg", DataArray::Type::Float64), m_gap = array("gap", DataArray::Type::Float64),
            m_st = array("stretched", DataArray::Type::UInt8), m_s = array("surface", DataArray::Type::Float64),
            m_prr = array("pi_rr", DataArray::Type::Float64), m_pzz = array("pi_zz", DataArray::Type::Float64);
  const capillary::CapillaryParams* cap = scene.capillary();
#if !PENDULAR_IO_WET
  cap = nullptr;  // a build without core/wet has no menisci to draw
#endif

  for (std::size_t q = 0; q < pl.pairs.size(); ++q) {
    const dem::Pair& pr = pl.pairs[q];
    const auto s = dem::image_shift(pr.image);
    const Eigen::Vector3d l = Eigen::Vector3d(P.x[pr.j], P.y[pr.j], P.z[pr.j]) + h * Eigen::Vector3d(s[0], s[1], s[2]) -
                              Eigen::Vector3d(P.x[pr.i], P.y[pr.i], P.z[pr.i]);
    const double dist = l.norm();
    const double ri = P.radius[pr.i], rj = P.radius[pr.j];
    const double overlap = ri + rj - dist;
    if (overlap > 0 && dist > 0) {
      const Eigen::Vector3d nrm = l / dist;
      const double fn = dem::normal_force_n(set.law, set.params, ri, rj, overlap);
      const dem::V3 st = pl.state[q].shear_force_n;
      const Eigen::Vector3d ft(st.x, st.y, st.z);
      add_line(C, x[pr.i], x[pr.i] + l);
      c_ids.u32.push_back(P.id[pr.i]);
      c_ids.u32.push_back(P.id[pr.j]);
      c_overlap.f64.push_back(overlap);
      c_fn.f64.push_back(fn);
      push3(c_ft.f64, ft);
      c_ftm.f64.push_back(ft.norm());
      push3(c_f.f64, ft - fn * nrm);
      ++coordination[pr.i];
      ++coordination[pr.j];
      ++out.contacts_count;
    }
#if PENDULAR_IO_WET
    if (cap && q < pl.meniscus.size() && pl.meniscus[q].present) {
      const capillary::PairStar ps = capillary::pair_star(*cap, ri, rj, dist - ri - rj);
      const tables::BridgeValues v = cap->table->lookup(ps.r, ps.ustar, ps.dstar);
      if (v.status == tables::LookupStatus::out_of_domain)
        throw std::runtime_error(capillary::pair_domain_error(*cap, ri, rj, P.id[pr.i], P.id[pr.j]));
      if (v.status != tables::LookupStatus::bridge) continue;  // as wet::measure_wet: not counted
      const double r2 = ps.r2_m;
      add_line(M, x[pr.i], x[pr.i] + l);
      m_ids.u32.push_back(P.id[pr.i]);
      m_ids.u32.push_back(P.id[pr.j]);
      m_f.f64.push_back(2 * std::numbers::pi * cap->gamma_n_per_m * r2 * v.fstar);
      const double vol = v.vstar * r2 * r2 * r2;
      m_v.f64.push_back(vol);
      out.liquid_volume_m3 += vol;
      m_d1.f64.push_back(v.delta1_rad * 180 / std::numbers::pi);
      m_d2.f64.push_back(v.delta2_rad * 180 / std::numbers::pi);
      m_gap.f64.push_back(ps.dstar * r2);
      m_st.u8.push_back(ps.dstar > 0 ? 1 : 0);
      m_s.f64.push_back(v.sstar * r2 * r2);
      m_prr.f64.push_back(v.pi_rr);
      m_pzz.f64.push_back(v.pi_zz);
      ++menisci[pr.i];
      ++menisci[pr.j];
      ++out.menisci_count;
    }
#endif
  }
  C.cell_data = {std::move(c_ids), std::move(c_overlap), std::move(c_fn), std::move(c_ft), std::move(c_ftm),
                 std::move(c_f)};
  M.cell_data = {std::move(m_ids), std::move(m_f), std::move(m_v), std::move(m_d1), std::move(m_d2),
                 std::move(m_gap), std::move(m_st), std::move(m_s), std::move(m_prr), std::move(m_pzz)};

  UnstructuredPiece& Pp = out.particles;
  DataArray id = array("id", DataArray::Type::UInt32), rad = array("radius", DataArray::Type::Float64),
            dia = array("diameter", DataArray::Type::Float64), vel = array("velocity", DataArray::Type::Float64, 3),
            vfl = array("velocity_fluctuation", DataArray::Type::Float64, 3),
            ang = array("angular_velocity", DataArray::Type::Float64, 3),
            frc = array("force", DataArray::Type::Float64, 3), crd = array("coordination", DataArray::Type::Int32),
            men = array("menisci", DataArray::Type::Int32);
  for (std::size_t i = 0; i < n; ++i) {
    push3(Pp.points, x[i]);
    Pp.connectivity.push_back(static_cast<std::int64_t>(i));
    Pp.offsets.push_back(static_cast<std::int64_t>(i + 1));
    Pp.types.push_back(kVtkVertex);
    id.u32.push_back(P.id[i]);
    rad.f64.push_back(P.radius[i]);
    dia.f64.push_back(2 * P.radius[i]);
    const Eigen::Vector3d vf(P.vx[i], P.vy[i], P.vz[i]);
    push3(vel.f64, vf + L * x[i]);
    push3(vfl.f64, vf);
    push3(ang.f64, Eigen::Vector3d(P.wx[i], P.wy[i], P.wz[i]));
    push3(frc.f64, Eigen::Vector3d(P.fx[i], P.fy[i], P.fz[i]));
  }
  crd.i32 = std::move(coordination);
  men.i32 = std::move(menisci);
  Pp.point_data = {std::move(id), std::move(rad), std::move(dia), std::move(vel), std::move(vfl),
                   std::move(ang), std::move(frc), std::move(crd), std::move(men)};

  out.cell = cell_piece(h);
  const std::vector<DataArray> fd = field_data(info, scene);
  out.particles.field_data = fd;
  out.contacts.field_data = fd;
  out.menisci.field_data = fd;
  out.cell.field_data = fd;
  return out;
}

}  // namespace pendular::io
