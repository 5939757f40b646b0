// How far beyond contact the neighbour list must reach for a meniscus mode: the neighbour range
// grows only as far as the mode needs (dem::NeighborSettings::range_factor).
#pragma once

#include "tables/bridge_table.h"
#include "capillary/meniscus_mode.h"

namespace pendular::capillary {

// Range beyond contact as a fraction of the pair's larger radius R2 (the unit of d*):
//   dry, contacts_only: 0 (a meniscus needs a contact, which the dry list already finds);
//   contacts_then_stretched, all_admissible: an upper bound of d*_rupt over the table's (r, u*)
//   domain, so that no pair holding a meniscus ever leaves the list (which would drop its state,
//   i.e. rupture it early, silently).
// The bound: the max of the stored rupture distances over every built (r, u*) node (the
// interpolant is exact there) and of rupture_distance() on a 129 x 129 grid over the covered
// (r, u*) box, times 1 + 1e-3 for the interpolant's overshoot between samples (C1 Hermite,
// relative node spacing of d*_rupt far below that). Domain: a built table for the non-dry modes;
// an empty table gives 0. Cost ~2e4 lookups: call at scene setup, not per step.
double interaction_range_factor(MeniscusMode mode, const tables::BridgeTable& table);

}  // namespace pendular::capillary
