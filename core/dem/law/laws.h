// The compositions of law_list.h as types, for the kernels: LawType<C, R> is the Law of contact law
// C with rolling model R, and with_law() calls a generic callable with the type a scene's
// (contact law, rolling model) pair names. Internal linkage, as every sub-model (dem/lanes.h).
#pragma once

#include <utility>

#include "dem/law/damping.h"
#include "dem/law/law.h"
#include "dem/law/law_list.h"
#include "dem/law/law_params.h"
#include "dem/law/normal_hertz.h"
#include "dem/law/normal_linear.h"
#include "dem/law/rolling.h"
#include "dem/law/tangential.h"
#include "dem/law/tangential_mindlin.h"

namespace pendular::dem::detail {
namespace {

template <RollingModel R> struct RollingOf;
#define PENDULAR_X(name, type) \
  template <> struct RollingOf<RollingModel::name> { using type_ = type; };
PENDULAR_DEM_ROLLING_MODELS(PENDULAR_X)
#undef PENDULAR_X

template <ContactLaw C, class Rolling> struct LawFor;
#define PENDULAR_X(name, normal, tangential, damping)  \
  template <class Rolling> struct LawFor<ContactLaw::name, Rolling> { \
    using type_ = Law<normal, tangential, damping, Rolling>;          \
  };
PENDULAR_DEM_CONTACT_LAWS(PENDULAR_X)
#undef PENDULAR_X

template <ContactLaw C, RollingModel R>
using LawType = typename LawFor<C, typename RollingOf<R>::type_>::type_;

// Index of a (law, rolling) pair in the kernel tables.
constexpr int law_index(ContactLaw c, RollingModel r) {
  return static_cast<int>(c) * kRollingModelCount + static_cast<int>(r);
}
inline constexpr int kLawCount = kContactLawCount * kRollingModelCount;

// f.template operator()<L, index>() for the law type L the pair names.
template <class F>
decltype(auto) with_law(ContactLaw c, RollingModel r, F&& f) {
  switch (c) {
#define PENDULAR_ROLL(rname, rtype)   \
  case RollingModel::rname:           \
    return std::forward<F>(f).template operator()<LawType<C_, RollingModel::rname>, law_index(C_, RollingModel::rname)>();
#define PENDULAR_X(cname, ...)                           \
  case ContactLaw::cname: {                              \
    constexpr ContactLaw C_ = ContactLaw::cname;         \
    switch (r) { PENDULAR_DEM_ROLLING_MODELS(PENDULAR_ROLL) } \
    break;                                               \
  }
    PENDULAR_DEM_CONTACT_LAWS(PENDULAR_X)
#undef PENDULAR_X
#undef PENDULAR_ROLL
  }
  using R = decltype(std::forward<F>(f).template operator()<LawType<ContactLaw::linear, RollingModel::none>, 0>());
  if constexpr (!std::is_void_v<R>) return R{};
}

}  // namespace
}  // namespace pendular::dem::detail
