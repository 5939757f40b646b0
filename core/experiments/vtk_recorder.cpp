#include "experiments/vtk_recorder.h"

#include <string>

#include "dem/scene.h"
#include "experiments/validate.h"

namespace pendular::experiments {

VtkRecorder::VtkRecorder(Observer& inner, VtkOutput settings)
    : inner_(inner), settings_(std::move(settings)), series_(settings_.dir) {
  if (auto e = check(settings_)) throw_field_error(*e);
}

void VtkRecorder::on_record(const dem::Scene& scene, const RecordPoint& r) {
  bool write = r.at_rest;
  if (!write && r.phase == "loading") {
    // Strain-spaced loading records; the first (at zero strain) and the last always.
    write = r.strain >= next_strain_ || r.last;
    if (write)
      while (next_strain_ <= r.strain) next_strain_ += settings_.every_strain;
  } else if (!write && settings_.every_steps > 0) {
    write = scene.steps_done() >= next_step_;
    if (write) next_step_ = scene.steps_done() + settings_.every_steps;
  }
  if (!write) return;
  if (settings_.max_records > 0 && written_.size() >= settings_.max_records)
    throw VtkLimitReached("VTK output reached its limit of " + std::to_string(settings_.max_records) +
                          " records (record " + std::to_string(written_.size() + 1) + " at step " +
                          std::to_string(scene.steps_done()) + ")");
  if (settings_.max_bytes > 0 && series_.bytes() + series_.last_record_bytes() > settings_.max_bytes)
    throw VtkLimitReached("VTK output reached its limit of " + std::to_string(settings_.max_bytes) + " bytes (" +
                          std::to_string(series_.bytes()) + " bytes in " + std::to_string(written_.size()) +
                          " records, the next about " + std::to_string(series_.last_record_bytes()) + " more)");
  io::FrameInfo info;
  info.step = scene.steps_done();
  info.time_s = scene.time_s();
  info.strain = r.strain;
  info.phase = std::string(r.phase);
  info.suction_pa = scene.capillary() ? scene.capillary()->suction_pa : 0.0;
  written_.push_back(series_.write(scene, info));
  if (settings_.max_bytes > 0 && series_.bytes() > settings_.max_bytes)
    throw VtkLimitReached("VTK output reached its limit of " + std::to_string(settings_.max_bytes) + " bytes (" +
                          std::to_string(series_.bytes()) + " bytes after record " + std::to_string(written_.size()) +
                          ")");
}

}  // namespace pendular::experiments
