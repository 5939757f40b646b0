// Public API of the wet DEM pieces (namespace pendular::wet), pendular regime, paper Sections 3-4.
//
//   MeniscusMode, to_string, parse_meniscus_mode                                -- meniscus_mode.h
//   CapillaryParams, validate(params)                                           -- capillary_params.h
//   Meniscus, CapillaryResult capillary_pair(params, r1, r2, gap, in_contact, state),
//     pair_domain_error, check_radii, liquid_volume_m3                          -- capillary_pair.h
//   double interaction_range_factor(mode, table)                                -- interaction_range.h
//   double saturation(liquid, cell, solid)                                      -- saturation.h
//   MeniscusCaps caps_of(...), double overlapping_menisci_fraction(n, menisci)  -- menisci_overlap.h
//   WetStress (Eq. 17 and force-based sigma_cap, Eq. 18 p_chi / p_gamma)        -- wet_stress.h
//
// Units: SI at every boundary (names *_m, *_pa, *_n_per_m, *_m3); dimensionless inside as in
// the paper (lengths / R2, R2 the larger radius of a pair, r = R2/R1, u* = u_c R2/gamma,
// F* = F/(2 pi gamma R2), V* = V/R2^3). See docs/wet.md.
#pragma once

#include "capillary/capillary_pair.h"
#include "capillary/capillary_params.h"
#include "capillary/interaction_range.h"
#include "wet/menisci_overlap.h"
#include "capillary/meniscus_mode.h"
#include "wet/saturation.h"
#include "wet/wet_stress.h"
