// Where a triaxial test may find the dry sample it would otherwise prepare (compaction and
// stabilisation: experiments/prepared_sample.h), and leave the one it prepared. The protocol
// looks up a key it derives from everything that determines that sample; a hit continues from the
// stored state, bit-identical to preparing anew. Core defines only the interface: the daemon backs
// it with its store, pendular-run with a directory (or nothing: then nothing changes).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace pendular::experiments {

class SampleCache {
 public:
  virtual ~SampleCache() = default;
  // The bytes stored under `key`, or nullopt. A cache that cannot read says nullopt (and logs):
  // a miss only costs the preparation.
  virtual std::optional<std::vector<std::uint8_t>> find(const std::string& key) = 0;
  // Stores `bytes` under `key`, replacing what was there. Must not throw: a sample that cannot be
  // stored (disk full) costs the next job a preparation, never this job its result.
  virtual void put(const std::string& key, const std::vector<std::uint8_t>& bytes) = 0;
  // The run starts from the stored sample under `key`.
  virtual void on_used(const std::string& /*key*/) {}
  // The bytes under `key` could not be used (damaged, another format, another sample's key):
  // the run prepares anew and puts the fresh sample over them.
  virtual void on_damaged(const std::string& /*key*/, const std::string& /*why*/) {}
};

}  // namespace pendular::experiments
