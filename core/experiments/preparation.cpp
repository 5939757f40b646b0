#include "experiments/preparation.h"

namespace pendular::experiments {

const char* to_string(Preparation p) noexcept {
  switch (p) {
    case Preparation::paper: return "paper";
    case Preparation::dense: return "dense";
    case Preparation::loose: return "loose";
    case Preparation::custom: break;
  }
  return "custom";
}

std::optional<Preparation> parse_preparation(std::string_view text) noexcept {
  for (Preparation p : {Preparation::paper, Preparation::dense, Preparation::loose, Preparation::custom})
    if (text == to_string(p)) return p;
  return std::nullopt;
}

}  // namespace pendular::experiments
