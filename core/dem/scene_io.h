// A scene state (dem/scene_state.h) as bytes and back: versioned, little-endian, every double as
// its 8 bytes (so a state comes back bit for bit), ended by an FNV-1a 64 checksum of every byte
// before it. Layout:
//   "PNDLSCNE" | u32 format | settings | cell h, L | dt, time, steps | particles | pair list |
//   last measure | u64 checksum
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "dem/scene_state.h"

namespace pendular::dem {

// Bump when the layout changes; a blob of another format is refused, never guessed at.
// 2: a meniscus is its presence and F* (format 1 also held V* and the filling angles).
inline constexpr std::uint32_t kSceneStateFormat = 2;

std::vector<std::uint8_t> serialize_scene_state(const SceneState& s);
// Appends the same bytes (without magic, format or checksum) to a larger blob's writer, and reads
// them back from one: for formats that embed a scene (experiments/prepared_sample.h).
namespace bytes {
struct Writer;
struct Reader;
}  // namespace bytes
void write_scene_state(bytes::Writer& w, const SceneState& s);
// false (with `why`) on a short or inconsistent body (check_scene_state).
bool read_scene_state(bytes::Reader& r, SceneState* out, std::string* why);

// nullopt, with `error` saying why, for a blob that is truncated, damaged (checksum), of another
// format, or that describes a state no scene can hold (check_scene_state). The restored settings
// have threads 1 and simd automatic; a wet state's capillary block has no table.
std::optional<SceneState> deserialize_scene_state(const std::uint8_t* data, std::size_t size,
                                                  std::string* error = nullptr);
std::optional<SceneState> deserialize_scene_state(const std::vector<std::uint8_t>& blob, std::string* error = nullptr);

}  // namespace pendular::dem
