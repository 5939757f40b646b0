// A precomputed, immutable table of stable capillary bridges over the (r, u*) domain of a scene,
// each (r, u*) node holding the whole stable branch from contact (d* = 0) to rupture.
//
// Interpolation: tensor-product cubic Hermite in (x, y, s) with node derivatives from cubic
// splines along the grid lines (C1 everywhere, exact at the nodes, O(h^4) error), where x, y map
// r and u* (log r, log u* in scene mode; r, u* in blanket mode) and s = sqrt(1 - d*/d*_rupt(r, u*))
// is the branch variable (s = 1 at contact, 0 at rupture): the branch has a square-root
// singularity in d* at rupture but is analytic in s. d*_rupt(r, u*) is itself a bicubic Hermite
// interpolant of d*_rupt^(-1/4) (scene) or log d*_rupt (blanket). Blanket tables interpolate
// log F*, log V* (V* spans decades),
// scene tables F*, V* themselves; S* = 2 pi_rr + pi_zz (Eq. 11) exactly. See docs/tables.md.
//
// Admissibility (paper Section 2.1): bridges have delta1 in (0, 90 deg - theta]. At small u* and
// large r the stable branch reaches that end before contact; the table holds the branch continued
// past it (column.h) as interpolation support only, and every lookup whose interpolated delta1
// exceeds 90 deg - theta answers no_admissible_bridge: in particular a pair whose (r, u*) has no
// admissible contact bridge gets no_admissible_bridge at contact. That region is physics, covered
// by the table and distinct from out_of_domain.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "tables/spec.h"

namespace pendular::tables {

enum class LookupStatus : std::uint8_t {
  bridge,         // a stable bridge exists: all values are set
  no_bridge,      // (r, u*) covered, d* beyond the (interpolated) rupture distance
  out_of_domain,  // (r, u*) not covered by the table, or a NaN input: see domain_error()
  // (r, u*) covered and d* within rupture, but the stable bridge there would have delta1 >
  // 90 deg - theta (a concave bridge, excluded by the paper's model): no meniscus. Only
  // dstar_rupture is set.
  no_admissible_bridge,
};
const char* to_string(LookupStatus s) noexcept;

struct BridgeValues {
  LookupStatus status = LookupStatus::out_of_domain;
  bool exists = false;  // status == bridge
  double fstar = 0, vstar = 0;            // F / (2 pi gamma R2), V / R2^3
  double delta1_rad = 0, delta2_rad = 0;  // filling angles, small and large sphere
  double sstar = 0, pi_rr = 0, pi_zz = 0; // meniscus area and orientation tensor (/ R2^2)
  double dstar_rupture = 0;               // set for bridge and no_bridge
  double error_bound = 0;                 // the table's validated max relative error of F*, V*
};

struct BuildStats {
  double build_s = 0;        // wall time of build()
  std::size_t nodes = 0;     // (r, u*, s) nodes holding data
  std::size_t columns = 0;   // (r, u*) nodes (one stable branch each)
  int nr = 0, nu = 0, ns = 0;  // grid sizes along r, u*, s (including unused nodes)
  // Max relative error of F* and V* at cell centres (midpoints in all three variables) of a
  // deterministic sample of cells, against direct solves: the table's error estimate.
  double max_rel_err = 0;
  int validation_points = 0;
  int refinements = 0;       // grid refinement rounds after the pilot
  int threads = 1;
  long long solves = 0;      // bridge solves spent (nodes + validation)
  // Admissibility (see above). Columns whose contact bridge is continued past delta1 =
  // 90 deg - theta (interpolation support: inside the domain, or just outside it), and the
  // (r, u*) cells meeting the domain that are masked entirely or in part.
  std::size_t continued_columns = 0;
  int masked_cells = 0, mixed_cells = 0;
  // Validation points (cell centres) where the solver has no admissible bridge, points where the
  // table's mask disagrees with the solver, and the largest |delta1 - (90 deg - theta)| of the
  // solver's bridge at such a point (degrees): the width of the band around the region's
  // boundary where the table may say the wrong thing.
  int mask_points = 0, mask_mismatches = 0;
  double mask_band_deg = 0;
};

// Why build() failed (with its InputError message).
enum class BuildFailure : std::uint8_t {
  none,
  invalid_input,   // the spec: InputError::field names the field (validate())
  target_not_met,  // the accuracy target was not reached within the refinement caps; field
                   // "rel_accuracy", the message says the error reached
  solver,          // a column or validation solve failed (field empty): a fault, report it
};

namespace detail {
struct TableData;
}

class BridgeTable {
 public:
  BridgeTable();  // empty table: nodes() == 0, every lookup is out_of_domain

  // Builds the table for a validated spec with `threads` worker threads (<= 0: hardware count).
  // The result is bit-identical for any thread count. `progress` (optional) receives fractions in
  // [0, 1], non-decreasing, from one thread at a time. The grid is refined until the validation
  // error stats().max_rel_err is at most rel_accuracy / 2; a table that cannot reach it within
  // the refinement caps is not returned. Returns nullopt and sets *error (and *failure) if the
  // spec is invalid, the target is not met or a node fails.
  static std::optional<BridgeTable> build(const TableSpec& spec, int threads,
                                          std::function<void(double fraction)> progress = {},
                                          InputError* error = nullptr, BuildFailure* failure = nullptr);

  // Hot path (no allocation, no virtual call, O(1) cell index): the stable bridge at (r, u*, d*).
  // d* < 0 (overlap) is treated as contact, d* = 0. NaN or uncovered (r, u*) -> out_of_domain;
  // beyond rupture -> no_bridge; interpolated delta1 > 90 deg - theta -> no_admissible_bridge.
  BridgeValues lookup(double r, double ustar, double dstar) const noexcept;

  // The DEM step's path: only F* (and the rupture distance), a sixth of lookup()'s interpolation
  // work (a third in cells the admissibility boundary crosses). Same domain and status as
  // lookup(); F* equal to rounding (~1e-15 relative).
  struct Force {
    LookupStatus status = LookupStatus::out_of_domain;
    double fstar = 0;
    double dstar_rupture = 0;
  };
  Force lookup_force(double r, double ustar, double dstar) const noexcept;

  // True if (r, u*) is covered (r, u* as in lookup; relative tolerance 1e-9 on the boundaries).
  bool in_domain(double r, double ustar) const noexcept;
  // nullopt if covered; otherwise a message naming the variable and the covered range.
  std::optional<std::string> domain_error(double r, double ustar) const;
  // Interpolated d*_rupt at (r, u*); 0 if out of domain. Where no admissible bridge exists at any
  // distance this is the continued branch's maximum distance: an upper bound of where a lookup can
  // answer bridge.
  double rupture_distance(double r, double ustar) const noexcept;
  // True if (r, u*) is covered and its contact bridge (d* = 0) is admissible, i.e.
  // lookup(r, ustar, 0).status == bridge.
  bool contact_admissible(double r, double ustar) const noexcept;

  const TableSpec& spec() const;
  const BuildStats& stats() const;
  std::size_t nodes() const noexcept;
  bool empty() const noexcept { return nodes() == 0; }

  // Covered ranges (blanket: u* from 0; scene: u_c rmin/gamma .. u_c rmax/gamma over suctions).
  double ustar_min() const noexcept;
  double ustar_max() const noexcept;
  double r_max() const noexcept;  // r ranges over [1, r_max()]

  // Versioned little-endian binary: magic "PNDLRTBL", format version, solver version, spec,
  // stats, grid, node values, FNV-1a 64 checksum of everything before it. Node derivatives are
  // recomputed on load (deterministically), so serialize(deserialize(b)) == b.
  std::vector<std::uint8_t> serialize() const;
  // Never throws or crashes on arbitrary bytes: truncation, bad magic, version mismatch, checksum
  // mismatch or inconsistent sizes return nullopt with *error set.
  static std::optional<BridgeTable> deserialize(const std::uint8_t* data, std::size_t size,
                                                std::string* error = nullptr);
  static std::optional<BridgeTable> deserialize(const std::vector<std::uint8_t>& blob,
                                                std::string* error = nullptr);

  // build() with at most max_rounds refinement rounds after the pilot grid (build: 6), so that
  // tests can reach the "target not met" failure quickly.
  static std::optional<BridgeTable> build_limited(const TableSpec& spec, int threads,
                                                  std::function<void(double fraction)> progress,
                                                  InputError* error, BuildFailure* failure, int max_rounds);

  // Internal representation (for accuracy/export code in core/tables).
  const detail::TableData* data() const noexcept { return data_.get(); }

 private:
  explicit BridgeTable(std::shared_ptr<const detail::TableData> d);
  std::shared_ptr<const detail::TableData> data_;  // immutable, shared by copies (thread-safe reads)
};

}  // namespace pendular::tables
