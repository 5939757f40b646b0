// Named sample preparations, so that a user picks a sample and not an undocumented knob. A sample
// is a loose cloud compacted isotropically to the protocol's stress with a contact friction lower
// than the loading one (the lower, the denser; experiments/isotropic.h), then re-balanced at the
// loading friction. The presets fix that compaction friction:
//   paper   the default: the value at which the dry sample, at the paper's Table 1 parameters and
//           20,000 particles, reaches the paper's friction angle (30.1 deg, the Mohr-Coulomb fit
//           of phi and c over the peaks at sigma3 = 10 and 20 kPa, as the paper fits its wet
//           samples); procedure and measured curve in docs/calibration.md
//   dense   frictionless compaction, the densest sample this protocol makes
//   loose   compaction at the loading friction (30 deg): the loosest
//   custom  the compaction friction a spec gives (IsotropicSpec::preset, compaction_friction_deg)
// This is the one place that maps a preset to its parameters.
#pragma once

#include <optional>
#include <string_view>

namespace pendular::experiments {

enum class Preparation { paper, dense, loose, custom };
inline constexpr Preparation kDefaultPreparation = Preparation::paper;

// docs/calibration.md: bench/calibration/preparation_scan.py measures the curve this is read from.
inline constexpr double kPaperCompactionFrictionDeg = 1.75;
inline constexpr double kDenseCompactionFrictionDeg = 0.0;
inline constexpr double kLooseCompactionFrictionDeg = 30.0;

// The compaction friction of a preset, deg; nullopt for custom (the spec gives it).
constexpr std::optional<double> preset_compaction_friction_deg(Preparation p) noexcept {
  switch (p) {
    case Preparation::paper: return kPaperCompactionFrictionDeg;
    case Preparation::dense: return kDenseCompactionFrictionDeg;
    case Preparation::loose: return kLooseCompactionFrictionDeg;
    case Preparation::custom: break;
  }
  return std::nullopt;
}

// "paper", "dense", "loose", "custom"; parse: nullopt for any other text.
const char* to_string(Preparation p) noexcept;
std::optional<Preparation> parse_preparation(std::string_view text) noexcept;

}  // namespace pendular::experiments
