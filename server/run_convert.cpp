#include "run_convert.h"

#include <fcntl.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "experiment_spec.h"

namespace pendular::server {

namespace v1 = pendular::v1;
namespace ex = pendular::experiments;

ex::ExperimentSpec to_core_spec(const v1::ExperimentSpec& spec) {
  switch (spec.protocol_case()) {
    case v1::ExperimentSpec::kIsotropic: return to_isotropic(spec);
    case v1::ExperimentSpec::kTriaxial: return to_triaxial(spec);
    case v1::ExperimentSpec::kSwcc: return to_swcc(spec);
    case v1::ExperimentSpec::PROTOCOL_NOT_SET: break;
  }
  throw std::invalid_argument("protocol must be one of isotropic, triaxial, swcc, got none");
}

void to_proto(const ex::RunSummary& s, v1::ResultSummary* o) {
  o->set_particles(static_cast<std::int32_t>(s.particles));
  o->set_porosity_initial(s.porosity_initial);
  o->set_peak_q_pa(s.peak_q_pa);
  o->set_peak_p_pa(s.peak_p_pa);
  o->set_phi_peak_deg(s.phi_peak_deg);
  o->set_residual_q_pa(s.residual_q_pa);
  o->set_steps(s.steps);
  o->set_wall_s(s.wall_s);
  o->set_particle_steps_per_s(s.particle_steps_per_s);
  o->set_contacts_per_particle(s.contacts_per_particle);
  o->set_porosity(s.porosity);
  o->set_p_pa(s.p_pa);
  o->set_coordination(s.coordination);
  o->set_saturation(s.saturation);
  o->set_eta_cont_peak(s.eta_cont_peak);
  o->set_p_cont_at_peak_pa(s.p_cont_at_peak_pa);
  o->set_q_cont_at_peak_pa(s.q_cont_at_peak_pa);
  o->set_strain_at_peak(s.strain_at_peak);
  o->set_residual_p_pa(s.residual_p_pa);
  o->set_phi_residual_deg(s.phi_residual_deg);
  o->set_max_lateral_error(s.max_lateral_error);
  o->set_axial_strain_rate_per_s(s.axial_strain_rate_per_s);
  o->set_inertial_number(s.inertial_number);
  o->set_timestep_s(s.timestep_s);
  o->set_critical_timestep_s(s.critical_timestep_s);
  o->set_preparation_steps(s.preparation_steps);
  o->set_loading_steps(s.loading_steps);
  o->set_unbalanced(s.unbalanced);
  o->set_converged(s.converged);
  o->set_completed(s.completed);
  o->set_pairs_without_bridge(s.pairs_without_bridge);
}

void to_proto(const ex::SeriesRecord& r, v1::SeriesRow* o) {
  o->set_step(r.step);
  o->set_axial_strain(r.axial_strain);
  o->set_volumetric_strain(r.volumetric_strain);
  o->set_p_pa(r.p_pa);
  o->set_q_pa(r.q_pa);
  o->set_porosity(r.porosity);
  o->set_coordination(r.coordination);
  o->set_sigma_axial_pa(r.sigma_axial_pa);
  o->set_sigma_lateral_pa(r.sigma_lateral_pa);
  o->set_p_cont_pa(r.p_cont_pa);
  o->set_q_cont_pa(r.q_cont_pa);
  o->set_saturation(r.saturation);
  o->set_menisci(r.menisci);
  o->set_p_cap_pa(r.p_cap_pa);
  o->set_q_cap_pa(r.q_cap_pa);
  o->set_p_chi_pa(r.p_chi_pa);
  o->set_p_gamma_pa(r.p_gamma_pa);
  o->set_p_cap_forces_pa(r.p_cap_forces_pa);
  o->set_suction_pa(r.suction_pa);
  o->set_overlapping_menisci_fraction(r.overlapping_menisci_fraction);
  o->set_time_s(r.time_s);
  o->set_unbalanced(r.unbalanced);
  o->set_pairs_without_bridge(r.pairs_without_bridge);
}

void to_proto(const ex::RunResult& r, v1::RunOutput* o) {
  o->set_kind(r.kind);
  to_proto(r.summary, o->mutable_summary());
  o->mutable_series()->Reserve(static_cast<int>(r.series.size()));
  for (const auto& rec : r.series) to_proto(rec, o->add_series());
  o->set_cancelled(r.cancelled);
  o->set_failure(r.failure);
}

v1::RunOutput run_spec(const v1::ExperimentSpec& spec, ex::Observer& observer, const ex::TableProvider& provider,
                       ex::SampleCache* cache) {
  ex::ExperimentSpec core = to_core_spec(spec);
  if (provider) ex::set_table_provider(core, provider);
  const ex::RunResult r = ex::run_experiment(core, observer, cache);
  v1::RunOutput out;
  to_proto(r, &out);
  return out;
}

namespace {
// Share of a triaxial job's wall time spent preparing the sample: a rough
// split, used only to turn phase fractions into one job fraction for ETAs.
constexpr double kPreparationShare = 0.3;
constexpr double kCompactionShare = 0.25;
}  // namespace

JobProgressTracker::JobProgressTracker(std::string job_id, std::string kind)
    : id_(std::move(job_id)), triaxial_(kind == "triaxial") {}

v1::JobProgress JobProgressTracker::update(const ex::Progress& p) {
  double f = p.fraction;
  // A triaxial: compaction, then the short re-balance (stabilisation, wetting), then loading.
  if (triaxial_)
    f = p.phase == "loading"      ? kPreparationShare + (1 - kPreparationShare) * p.fraction
        : p.phase == "compaction" ? kCompactionShare * p.fraction
                                  : kCompactionShare + (kPreparationShare - kCompactionShare) * p.fraction;
  f = std::clamp(f, last_fraction_, 1.0);  // never runs backwards
  last_fraction_ = f;
  v1::JobProgress out;
  out.set_id(id_);
  out.set_state("running");
  out.set_phase(std::string(p.phase));
  out.set_step(p.step);
  out.set_fraction(f);
  out.set_strain(p.strain);
  out.set_p_pa(p.p_pa);
  out.set_q_pa(p.q_pa);
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  out.set_eta_s(f > 0.01 ? elapsed * (1 - f) / f : -1);
  return out;
}

std::string encode_run_output(const v1::RunOutput& out) {
  v1::RunOutputFile f;
  std::string payload = out.SerializeAsString();
  f.set_size(static_cast<std::int64_t>(payload.size()));
  f.set_crc32(static_cast<std::uint32_t>(
      crc32(crc32(0L, Z_NULL, 0), reinterpret_cast<const Bytef*>(payload.data()), static_cast<uInt>(payload.size()))));
  f.set_payload(std::move(payload));
  return f.SerializeAsString();
}

bool decode_run_output(const std::string& bytes, v1::RunOutput* out, std::string* why) {
  v1::RunOutputFile f;
  if (bytes.empty() || !f.ParseFromString(bytes)) {
    *why = "not a result file (" + std::to_string(bytes.size()) + " bytes that do not parse)";
    return false;
  }
  const std::string& p = f.payload();
  if (static_cast<std::int64_t>(p.size()) != f.size()) {
    *why = "truncated: payload of " + std::to_string(p.size()) + " bytes, the file says " + std::to_string(f.size());
    return false;
  }
  const auto crc = static_cast<std::uint32_t>(
      crc32(crc32(0L, Z_NULL, 0), reinterpret_cast<const Bytef*>(p.data()), static_cast<uInt>(p.size())));
  if (crc != f.crc32()) {
    *why = "checksum mismatch (CRC-32 " + std::to_string(crc) + ", the file says " + std::to_string(f.crc32()) + ")";
    return false;
  }
  if (!out->ParseFromString(p)) {
    *why = "the payload does not parse as a RunOutput";
    return false;
  }
  return true;
}

void write_file_atomically(const std::string& path, const std::string& bytes) {
  const std::string tmp = path + ".partial";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error("cannot write " + tmp + ": " + std::strerror(errno));
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int e = errno;
      ::close(fd);
      throw std::runtime_error("cannot write " + tmp + ": " + std::strerror(e));
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) throw std::runtime_error("cannot write " + tmp + ": " + std::strerror(errno));
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    throw std::runtime_error("cannot rename " + tmp + " to " + path + ": " + std::strerror(errno));
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path + ": " + std::strerror(errno));
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace pendular::server
