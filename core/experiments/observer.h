// Progress reporting and cancellation for long protocols. Called at record points only (never per
// step or per contact), so a virtual interface costs nothing measurable.
#pragma once

#include <cstdint>
#include <string_view>

namespace pendular::experiments {

struct Progress {
  std::string_view phase;      // "compaction", "stabilisation", "loading", "bench"
  std::int64_t step = 0;       // steps done in this phase
  double fraction = 0.0;       // 0..1 estimate of phase completion
  double strain = 0.0;         // axial strain (triaxial) or volumetric strain (compaction)
  double p_pa = 0.0;           // mean total stress
  double q_pa = 0.0;           // deviator (axial - lateral mean)
  double eta_s = -1.0;         // wall-clock estimate to the end of the phase; < 0 if unknown
};

class Observer {
 public:
  virtual ~Observer() = default;
  virtual void on_progress(const Progress&) {}
  // Polled at record points; returning true stops the protocol at the next check (result flagged).
  virtual bool cancel_requested() { return false; }
};

// Observer that ignores everything.
class NullObserver final : public Observer {};

}  // namespace pendular::experiments
