#include "capillary/meniscus_mode.h"

#include <array>
#include <utility>

namespace pendular::capillary {
namespace {
constexpr std::array<std::pair<MeniscusMode, const char*>, 4> kNames{{
    {MeniscusMode::dry, "dry"},
    {MeniscusMode::contacts_only, "contacts_only"},
    {MeniscusMode::contacts_then_stretched, "contacts_then_stretched"},
    {MeniscusMode::all_admissible, "all_admissible"},
}};
}  // namespace

const char* to_string(MeniscusMode m) noexcept {
  for (const auto& [mode, name] : kNames)
    if (mode == m) return name;
  return "unknown";
}

std::optional<MeniscusMode> parse_meniscus_mode(std::string_view name) noexcept {
  for (const auto& [mode, text] : kNames)
    if (name == text) return mode;
  return std::nullopt;
}

}  // namespace pendular::capillary
