// One record of a scene as ParaView shows it: the particles (points), the contact network and the
// meniscus network (lines between centres) and the periodic cell (its 12 edges), each an
// UnstructuredGrid piece (io/vtk_xml.h). A pure function of the scene: nothing is stepped.
//
// Periodic images: particle centres are wrapped into the cell (reduced coordinates in [0, 1)); a
// pair's line starts at its first particle's wrapped centre and ends at the nearest image of the
// second (the centre plus the branch vector the force law uses), so a pair across the boundary
// is drawn whole, its far end up to one pair's reach outside the box, never as a line across the cell.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "dem/scene.h"
#include "io/vtk_xml.h"

namespace pendular::io {

// What a record is, written as field data of every piece and into the .pvd files.
struct FrameInfo {
  std::int64_t step = 0;     // the scene's steps done
  double time_s = 0;         // simulated time
  double strain = 0;         // the protocol's strain: axial (triaxial loading), volumetric otherwise
  double suction_pa = 0;     // the scene's suction (0 when dry)
  std::string phase;         // "loading", "compaction", "suction 2/5", ...
};

struct FramePieces {
  UnstructuredPiece particles, contacts, menisci, cell;
  std::size_t contacts_count = 0, menisci_count = 0;
  double liquid_volume_m3 = 0;  // sum over the menisci drawn
};

// Particles (point data): id, radius (m), diameter (m), velocity (m/s: the fluctuation plus the
// cell's affine field L x at the wrapped centre), velocity_fluctuation (m/s), angular_velocity
// (rad/s), force (N: the net force of the last step), coordination (contacts), menisci (bridges).
// Contacts (cell data, one line per pair with overlap > 0 now): ids, overlap (m), normal_force (N,
// repulsion positive: kn times the overlap, the elastic part of the scene's law), tangential_force
// (N, the stored spring force on the first particle), tangential_force_magnitude (N), force (N,
// the contact force on the first particle).
// Menisci (cell data, one line per pair holding a bridge the scene's table confirms, as
// wet::measure_wet counts them): ids, capillary_force (N, attraction), liquid_volume (m^3),
// delta1_deg (filling angle on the smaller sphere), delta2_deg (on the larger), gap (m, 0 at
// contact), stretched (1 apart, 0 at contact), surface (m^2, liquid-gas area), pi_rr and pi_zz
// (the meniscus's orientation tensor components of Eq. 21, divided by R2^2, the larger radius^2).
// Throws std::runtime_error naming the pair if a meniscus lies outside the scene's table.
FramePieces frame_pieces(const dem::Scene& scene, const FrameInfo& info);

}  // namespace pendular::io
