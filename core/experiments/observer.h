// Progress reporting and cancellation for long protocols. Called at record points only (never per
// step or per contact), so a virtual interface costs nothing measurable.
#pragma once

#include <cstdint>
#include <string_view>

namespace pendular::dem {
class Scene;
}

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

// A record point of a protocol, where the scene is worth keeping (e.g. as VTK files): every
// convergence check of a stress servo, every loading record, and the states at rest (the prepared
// sample, each point of a suction path). The step and time are the scene's own.
struct RecordPoint {
  std::string_view phase;  // as Progress::phase; "prepared" for the sample at the end of preparation
  double strain = 0.0;     // as Progress::strain
  bool at_rest = false;    // a state the protocol reports (measured at rest after convergence)
  bool last = false;       // the last record of its phase
};

class Observer {
 public:
  virtual ~Observer() = default;
  virtual void on_progress(const Progress&) {}
  // Called at record points only; the scene must not be kept. Throwing stops the protocol (the
  // exception reaches the protocol's caller): a recorder that cannot write says so.
  virtual void on_record(const dem::Scene&, const RecordPoint&) {}
  // Polled at record points; returning true stops the protocol at the next check (result flagged).
  virtual bool cancel_requested() { return false; }
};

// Observer that ignores everything.
class NullObserver final : public Observer {};

}  // namespace pendular::experiments
