// What the pair kernels read and write (internal to Scene): the kinematics and pair arrays of a
// step, the force outputs, the measuring sums and the blocked kernel's per-block pair buffer.
#pragma once

#include <cstddef>
#include <cstdint>

#include "capillary/meniscus.h"
#include "dem/law/law_params.h"
#include "dem/pair_state.h"
#include "dem/simd.h"
#include "dem/vec3.h"

namespace pendular::dem {

// Which pair kernel a step uses, measuring or not, dry or wet (all give the same bits, measured
// sums included): automatic = the blocked, vectorised kernel for wet steps and for dry chunks of at
// least KernelTable::blocked_min_pairs pairs, else the scalar rows (faster on small dry lists);
// scalar and blocked force one (tests, benchmarks).
enum class PairKernel { automatic, scalar, blocked };

}  // namespace pendular::dem

namespace pendular::capillary {
struct CapillaryParams;
}

namespace pendular::dem::detail {

struct KernelTable;

// Hot copy of the kinematics, one 96-byte record per particle, 32-byte aligned: x y z r | vx vy
// vz 1/m | wx wy wz 0 (the AVX-512 lanes load a record's four doubles at once; Scene keeps it).
inline constexpr std::size_t kKinStride = 12;

struct ForceInputs {
  const double *x, *y, *z, *vx, *vy, *vz, *wx, *wy, *wz, *radius, *inv_mass;
  const std::uint32_t* first;   // CSR row starts
  const std::uint32_t* packed;  // j | image << 27
  const std::uint32_t* owner;   // i of each pair (PairList::owner)
  const double* kin = nullptr;           // kKinStride doubles per particle (AVX-512 lanes only)
  const double* reduced_mass = nullptr;  // PairList::reduced_mass, or nullptr (the kernel divides)
  // PairList::reduced_radius and ::rolling_damping (law/law.h's PairConsts): set whenever the
  // scene's law reads them (Law::kNeedsReducedRadius, kCachesRollingDamping).
  const double* reduced_radius = nullptr;
  const double* rolling_damping = nullptr;
  PairState* state;
  RollingState* rolling = nullptr;       // parallel to packed; rolling laws only
  V3 shift[27];                 // Cartesian image vectors of the current cell
  double shift_x[27], shift_y[27], shift_z[27];  // the same by component (the SIMD lanes gather them)
  double l[9];                  // velocity gradient, row-major
  LawParams params;
  double dt_s;
  // The scene's law (its index in law_list.h's compositions, laws.h) and the kernel table of its
  // lanes (resolved and supported: Scene::simd()).
  int law = 0;
  const KernelTable* kernels = nullptr;
  // Capillary law (validated by Scene, mode != dry), or nullptr for the dry kernel.
  const capillary::CapillaryParams* capillary = nullptr;
  capillary::Meniscus* meniscus = nullptr;  // parallel to packed (PairList::meniscus); wet only
  BridgeCache* bridge = nullptr;            // parallel to packed (PairList::bridge); wet only
  bool lookup_apart = false;                // wet: mode all_admissible (every pair apart is looked up)
  // A measuring step's off-diagonal moments wanted (Measure::full); false (Measure::normal_stresses):
  // the blocked kernel sums only the diagonal ones (the scalar rows sum all, the step reports the
  // off-diagonal ones as NaN either way).
  bool measure_shear = true;
  PairKernel pair_kernel = PairKernel::automatic;
  // Parallel to packed: the pair's halo slot (halo.h), or kNoSlot when its partner is in the row's chunk.
  const std::uint32_t* slot_of = nullptr;
  double* slots = nullptr;  // kSlotDoubles per slot, written by the rows that own them
};

struct ForceOutputs {
  double *fx, *fy, *fz, *tx, *ty, *tz;
};

// Measuring-step sums of one chunk.
struct RowSums {
  double moment[9] = {};  // sum f2 (x) l, row-major
  double stiffness[3] = {};
  double force_sum = 0.0;
  double energy = 0.0;
  std::int64_t contacts = 0;
  // Wet kernel only.
  double capillary_moment[9] = {};  // sum f2_cap (x) l, row-major (f2_cap the capillary force on 2)
  std::int64_t menisci = 0;         // pairs holding a meniscus after this step's call
  // First pair (row order) whose (r, u*) the bridge table does not cover: the step must not go on.
  bool domain_error = false;
  std::uint32_t error_i = 0, error_j = 0;  // particle indices
};

// Per-pair results of one block of the blocked kernel (force_kernel.cpp), zero for a pair apart:
// the force on the first particle; without rolling, n x f_t (t*; pass 2 scales it by each radius);
// with rolling, the torques on the first and the second particle themselves (t*, m*). Wet: the
// pairs pass 1 left to the capillary pass.
inline constexpr std::uint32_t kBlock = 256;
struct PairBuffer {
  std::uint32_t slow[kBlock];  // pair indices q, ascending
  std::uint32_t nslow = 0;
  alignas(64) double fx[kBlock];
  alignas(64) double fy[kBlock];
  alignas(64) double fz[kBlock];
  alignas(64) double tx[kBlock];
  alignas(64) double ty[kBlock];
  alignas(64) double tz[kBlock];
  alignas(64) double mx[kBlock];  // rolling laws only: the torque on the second particle
  alignas(64) double my[kBlock];
  alignas(64) double mz[kBlock];
  // A measuring step's per-pair terms (MeasureTerms), or nullptr on an unmeasured step.
  struct MeasureTerms* terms = nullptr;
};

// A measuring step's per-pair terms of one block, by slot (the scalar rows' expressions, computed by
// the lanes of pass 1 and, for the pairs it leaves, the capillary pass; zero for a pair without
// one): force_kernel.cpp's measure_block adds them to the chunk's running sums in pair order, so
// that the sums are the scalar rows' bit for bit.
struct MeasureTerms {
  alignas(64) double moment[9][kBlock];      // f_a d_b of a contact (contact force on 1, branch 1 -> 2)
  alignas(64) double stiffness[3][kBlock];   // kn d_a^4 / |d|^2
  alignas(64) double force[kBlock];          // |f|
  alignas(64) double energy[kBlock];         // the springs' elastic energy
  alignas(64) double contact[kBlock];        // 1 for a contact, else 0
  alignas(64) double capillary[9][kBlock];   // fc_a d_b of a pair holding a bridge (wet)
  alignas(64) double meniscus[kBlock];       // 1 for a pair holding a bridge, else 0 (wet)
};

// Constants of one integration step.
struct StepConsts {
  double dt, alpha;
  double l[9];  // velocity gradient
  double m[9];  // affine map from the list build to the end of this step
};

}  // namespace pendular::dem::detail
