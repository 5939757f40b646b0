// Damping inside the pair. Quasi-static paths use none here and Cundall's local damping in the
// integrator instead; the peer-bench decks use viscous damping (LAMMPS gran/hooke/history).
#pragma once

#include "dem/lanes.h"
#include "dem/law/law_params.h"

namespace pendular::dem::detail {
namespace {

struct NoPairDamping {
  static constexpr bool kActive = false;
  template <class T> static T normal(const LawParams&, T, T) { return Lanes<T>::zero(); }
  template <class T> static V3T<T> tangential(const LawParams&, T, V3T<T>) { return zero3<T>(); }
};

// gamma times the effective mass times the relative velocity.
struct ViscousDamping {
  static constexpr bool kActive = true;
  // Extra repulsion when approaching (vn < 0).
  template <class T> static T normal(const LawParams& p, T meff, T vn) { return -p.gamma_n_per_s * meff * vn; }
  template <class T> static V3T<T> tangential(const LawParams& p, T meff, V3T<T> vt) {
    return (p.gamma_t_per_s * meff) * vt;
  }
};

}  // namespace
}  // namespace pendular::dem::detail
