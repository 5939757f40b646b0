// The contact law's choice and parameters (Yade's IPhys inputs): which normal, tangential, damping
// and rolling sub-models a scene composes (dem/law/laws.h lists the compositions built), and the
// material numbers they read. Plain data, SI units.
#pragma once

#include <optional>
#include <string_view>

#include "dem/law/law_list.h"

namespace pendular::dem {

// The normal, tangential and damping models of a scene, one of law_list.h's lines:
//   linear         the paper's: kn = 2 Y R1 R2 / (R1 + R2), ks = P kn, Coulomb slider (Yade FrictMat)
//   hertz_mindlin  Hertz normal force, Mindlin no-slip tangential stiffness, Coulomb slider
//   peer_linear    the peer-bench decks': one constant kn, ks = P kn, viscous damping (LAMMPS gran/hooke)
enum class ContactLaw {
#define PENDULAR_X(name, ...) name,
  PENDULAR_DEM_CONTACT_LAWS(PENDULAR_X)
#undef PENDULAR_X
};
// Resistance to relative rolling: none, or sds (a spring-dashpot-slider on the rolling
// displacement, as LAMMPS `rolling sds`; dem/law/rolling.h).
enum class RollingModel {
#define PENDULAR_X(name, ...) name,
  PENDULAR_DEM_ROLLING_MODELS(PENDULAR_X)
#undef PENDULAR_X
};
inline constexpr int kContactLawCount = 0
#define PENDULAR_X(...) +1
    PENDULAR_DEM_CONTACT_LAWS(PENDULAR_X)
#undef PENDULAR_X
    ;
inline constexpr int kRollingModelCount = 0
#define PENDULAR_X(...) +1
    PENDULAR_DEM_ROLLING_MODELS(PENDULAR_X)
#undef PENDULAR_X
    ;

const char* to_string(ContactLaw l) noexcept;
const char* to_string(RollingModel r) noexcept;
std::optional<ContactLaw> parse_contact_law(std::string_view name) noexcept;
std::optional<RollingModel> parse_rolling_model(std::string_view name) noexcept;

struct LawParams {
  double young_pa = 50e6;             // linear: Y of the FrictMat convention; hertz_mindlin: E of the spheres
  double poisson_ratio = 0.25;        // hertz_mindlin only (E*, G*)
  double kn_n_per_m = 1450.0;         // peer_linear only
  double stiffness_ratio = 0.5;       // P = ks / kn (linear, peer_linear)
  double friction_coefficient = 0.57735026918962576;  // tan(30 deg)
  double gamma_n_per_s = 0.0;         // viscous damping (times effective mass), peer_linear only
  double gamma_t_per_s = 0.0;
  // Rolling resistance (RollingModel::sds): the rolling moment is capped at
  // rolling_friction R* fn (R* = R1 R2 / (R1 + R2)); its spring k_r = rolling_stiffness_ratio kn
  // (the normal model's contact stiffness); its dashpot rolling_damping_ratio of the critical
  // damping 2 sqrt(k_r m*), with m* the pair's reduced mass.
  double rolling_friction = 0.0;
  double rolling_stiffness_ratio = 0.5;
  double rolling_damping_ratio = 0.3;

  bool operator==(const LawParams&) const = default;
};

}  // namespace pendular::dem
