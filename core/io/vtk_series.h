// A directory of VTK records, one series per kind, for ParaView: particles_NNNN.vtu,
// contacts_NNNN.vtu, menisci_NNNN.vtu and cell_NNNN.vtu per record (NNNN = 0000, 0001, ...), and
// particles.pvd, contacts.pvd, menisci.pvd, cell.pvd listing every record with its time
// (timestep, s) and, as extra attributes, its step, strain, suction and phase. Open a .pvd in
// ParaView (File > Open): the time slider steps through the records.
//
// Each file is written through a temporary name and renamed, and the .pvd files are rewritten
// after every record, so the directory is readable at any moment and a killed run leaves a valid
// series of the records it finished.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "io/vtk_frame.h"

namespace pendular::io {

struct RecordSummary {
  std::size_t index = 0;  // NNNN
  std::size_t particles = 0, contacts = 0, menisci = 0;
  double liquid_volume_m3 = 0;
  std::uint64_t bytes = 0;  // of the record's four .vtu files
};

class VtkSeries {
 public:
  // Creates `dir` (and its parents) if needed. Throws WriteError (io/vtk_xml.h) naming the
  // directory if it cannot be created or is not a directory.
  explicit VtkSeries(std::string dir);

  // Writes record records() of `scene`. Throws WriteError naming the file on a write error (disk
  // full, ...); the records written before stay listed.
  RecordSummary write(const dem::Scene& scene, const FrameInfo& info);

  std::size_t records() const { return entries_.size(); }
  const std::string& dir() const { return dir_; }
  // The files this series wrote, relative to dir(): each record's four .vtu files in record order,
  // then the four .pvd files. Files of another run in the same directory are not listed.
  std::vector<std::string> files() const;
  // Their total size now, bytes (the .pvd files as last rewritten).
  std::uint64_t bytes() const { return record_bytes_ + pvd_bytes_; }
  // Size of the last record's .vtu files (0 before the first): the estimate of the next one.
  std::uint64_t last_record_bytes() const { return last_record_bytes_; }

 private:
  std::string dir_;
  std::vector<FrameInfo> entries_;
  std::uint64_t record_bytes_ = 0, pvd_bytes_ = 0, last_record_bytes_ = 0;
};

// The file name of record `index` of series `kind` ("particles", "contacts", "menisci", "cell").
std::string record_file_name(const std::string& kind, std::size_t index);

}  // namespace pendular::io
