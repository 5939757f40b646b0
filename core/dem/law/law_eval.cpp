#include "dem/law/law_eval.h"

#include "dem/law/laws.h"

namespace pendular::dem {

namespace {
template <class F>
double with_normal(ContactLaw law, F&& f) {
  return detail::with_law(law, RollingModel::none, [&]<class Law, int>() { return f.template operator()<Law>(); });
}
}  // namespace

double normal_force_n(ContactLaw law, const LawParams& p, double r1_m, double r2_m, double overlap_m) {
  return with_normal(law, [&]<class Law>() { return Law::NormalModel::eval(p, r1_m, r2_m, detail::reduced_radius(r1_m, r2_m), overlap_m).fn; });
}

double normal_stiffness_n_per_m(ContactLaw law, const LawParams& p, double r1_m, double r2_m, double overlap_m) {
  return with_normal(law, [&]<class Law>() { return Law::servo_stiffness(p, r1_m, r2_m, overlap_m); });
}

double tangential_stiffness_n_per_m(ContactLaw law, const LawParams& p, double r1_m, double r2_m, double overlap_m) {
  return with_normal(law, [&]<class Law>() {
    const auto n = Law::NormalModel::eval(p, r1_m, r2_m, detail::reduced_radius(r1_m, r2_m), overlap_m);
    return Law::TangentialModel::stiffness(p, n, r1_m, r2_m, overlap_m);
  });
}

double critical_timestep_s(ContactLaw law, const LawParams& p, double radius_m, double mass_kg) {
  return with_normal(law, [&]<class Law>() { return Law::NormalModel::critical_timestep_s(p, radius_m, mass_kg); });
}

}  // namespace pendular::dem
