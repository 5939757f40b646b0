// The contact laws built: one line each, its name (dem::ContactLaw::name, --contact-law name) and
// its composition of normal, tangential and damping sub-models (dem/law/*.h). Every law is built
// with each rolling model (dem::RollingModel) for every instruction set's lanes and the scalar
// rows, dry and wet. Adding a law is a sub-model file and one line here.
#pragma once

#define PENDULAR_DEM_CONTACT_LAWS(X)                                  \
  X(linear, YoungLinearNormal, LinearTangential, NoPairDamping)       \
  X(hertz_mindlin, HertzNormal, MindlinTangential, NoPairDamping)     \
  X(peer_linear, ConstantLinearNormal, LinearTangential, ViscousDamping)

#define PENDULAR_DEM_ROLLING_MODELS(X) \
  X(none, NoRolling)                   \
  X(sds, SdsRolling)
