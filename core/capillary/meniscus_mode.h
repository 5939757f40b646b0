// When a pair of particles holds a capillary bridge (meniscus life cycle), chosen once per scene.
#pragma once

#include <optional>
#include <string_view>

namespace pendular::capillary {

enum class MeniscusMode {
  dry,                      // no liquid: no meniscus ever
  contacts_only,            // a meniscus exists exactly while the particles touch (d <= 0)
  contacts_then_stretched,  // default, the paper's model: forms at contact, survives separation
                            // while d* < d*_rupt, then breaks; re-forms at the next contact
  all_admissible,           // every pair with d* < d*_rupt holds one (no history)
};

inline constexpr MeniscusMode kDefaultMeniscusMode = MeniscusMode::contacts_then_stretched;

// Stable names: "dry", "contacts_only", "contacts_then_stretched", "all_admissible".
const char* to_string(MeniscusMode m) noexcept;
// Exact (case-sensitive) inverse of to_string; nullopt for any other text.
std::optional<MeniscusMode> parse_meniscus_mode(std::string_view name) noexcept;

// True if the mode keeps state across steps (a meniscus's existence depends on its history).
constexpr bool has_history(MeniscusMode m) noexcept { return m == MeniscusMode::contacts_then_stretched; }

}  // namespace pendular::capillary
