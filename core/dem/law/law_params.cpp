#include "dem/law/law_params.h"

namespace pendular::dem {

const char* to_string(ContactLaw l) noexcept {
  switch (l) {
#define PENDULAR_X(name, ...) \
  case ContactLaw::name: return #name;
    PENDULAR_DEM_CONTACT_LAWS(PENDULAR_X)
#undef PENDULAR_X
  }
  return "?";
}

const char* to_string(RollingModel r) noexcept {
  switch (r) {
#define PENDULAR_X(name, ...) \
  case RollingModel::name: return #name;
    PENDULAR_DEM_ROLLING_MODELS(PENDULAR_X)
#undef PENDULAR_X
  }
  return "?";
}

std::optional<ContactLaw> parse_contact_law(std::string_view name) noexcept {
#define PENDULAR_X(n, ...) \
  if (name == #n) return ContactLaw::n;
  PENDULAR_DEM_CONTACT_LAWS(PENDULAR_X)
#undef PENDULAR_X
  return std::nullopt;
}

std::optional<RollingModel> parse_rolling_model(std::string_view name) noexcept {
#define PENDULAR_X(n, ...) \
  if (name == #n) return RollingModel::n;
  PENDULAR_DEM_ROLLING_MODELS(PENDULAR_X)
#undef PENDULAR_X
  return std::nullopt;
}

}  // namespace pendular::dem
