// VTK output of a protocol (core/io's series: particles, contacts, menisci, the cell, .pvd per
// series) as an Observer in front of the caller's: it forwards progress and cancellation and
// writes a record at the protocol's record points it selects.
//
// Which records: every state at rest (the prepared sample; each point of a suction path), the
// loading records of a triaxial test every `every_strain` of axial strain (and its last), and the
// servo's convergence checks (compaction, stabilisation, wetting, suction points) every
// `every_steps` steps of the scene (0: none).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "experiments/observer.h"
#include "io/vtk_series.h"

namespace pendular::experiments {

struct VtkOutput {
  std::string dir;               // where the series go (created); empty: no VTK output
  double every_strain = 0.01;    // triaxial loading, axial strain between records; in (0, 0.5]
  std::int64_t every_steps = 0;  // the servo phases, steps between records; 0: only the states at rest
  // Bounds on what one run may write (a daemon's per-job limits); 0: none. The recorder stops the
  // run (VtkLimitReached) rather than write record max_records + 1, or a record that would take
  // the series past max_bytes by the size of the previous record (or that did take it past).
  std::size_t max_records = 0;
  std::uint64_t max_bytes = 0;
};

// Checked by experiments/validate.h's check(const VtkOutput&).

// Thrown from on_record when a bound of VtkOutput is reached; the message says which.
class VtkLimitReached : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class VtkRecorder final : public Observer {
 public:
  // Creates the directory now (std::runtime_error naming it if it cannot).
  VtkRecorder(Observer& inner, VtkOutput settings);

  void on_progress(const Progress& p) override { inner_.on_progress(p); }
  bool cancel_requested() override { return inner_.cancel_requested(); }
  void on_record(const dem::Scene& scene, const RecordPoint& r) override;

  const std::vector<io::RecordSummary>& records() const { return written_; }
  const std::string& dir() const { return settings_.dir; }
  // The files written (relative to dir()) and their size: io::VtkSeries::files() and bytes().
  std::vector<std::string> files() const { return series_.files(); }
  std::uint64_t bytes() const { return series_.bytes(); }

 private:
  Observer& inner_;
  VtkOutput settings_;
  io::VtkSeries series_;
  std::vector<io::RecordSummary> written_;
  double next_strain_ = 0.0;
  std::int64_t next_step_ = 0;
};

}  // namespace pendular::experiments
