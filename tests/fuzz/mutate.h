// Structure-aware mutation of protobuf messages and of bytes, for the fuzz targets. Every choice
// comes from the caller's generator, so an input is reproduced from its seed.
#pragma once

#include <google/protobuf/message.h>

#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace pendular::fuzz {

using Rng = std::mt19937_64;

// A value from a set that probes edges (0, -0, signs, tiny, huge, NaN, infinities) or a random
// one over many decades.
double interesting_double(Rng& rng);
std::int64_t interesting_int(Rng& rng);
std::string interesting_string(Rng& rng, const std::vector<std::string>& words);

// Applies `edits` random edits to `m` (recursing into sub-messages to depth 4): set a scalar,
// clear a field, add or drop repeated elements, fill an unset sub-message. `words` are strings
// worth trying in string fields (mode names, known ids).
void mutate(google::protobuf::Message& m, Rng& rng, int edits, const std::vector<std::string>& words);

// Byte-level edits of text or a binary blob: flip bits, overwrite, insert, delete, duplicate,
// truncate.
void mutate_bytes(std::string& b, Rng& rng, int edits);

// True if any double or float anywhere in `m` is NaN (an OK answer must carry none).
bool has_nan(const google::protobuf::Message& m);

}  // namespace pendular::fuzz
