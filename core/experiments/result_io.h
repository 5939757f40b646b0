// The one layout of a result on disk and on stdout: the CSV columns and JSON fields that
// `pendular results` prints for a daemon's job (client/result_layout.h writes the same from the
// stored protobuf messages; a test holds the two to the same bytes). JSON goes through a JSON
// library: numbers in shortest round-trip form, a NaN or infinity as null, strings escaped.
#pragma once

#include <string>
#include <vector>

#include "experiments/run_result.h"

namespace pendular::experiments {

// The series columns of a kind: a suction path (swcc) has its own short list; every other kind
// has every SeriesRecord field, in the order of pendular.v1.SeriesRow.
std::vector<std::string> series_columns(const std::string& kind);
// Header line, then one line per record; a non-finite number is an empty cell.
std::string series_csv(const RunResult& r);
// What pendular-run adds beside the result (the daemon has no VTK records).
struct ResultExtras {
  bool vtk = false;
  std::string vtk_dir;
  std::size_t vtk_records = 0;
};
// {"kind": ..., "summary": {...}, "series": [...]} (series only when asked), then "vtk_dir" and
// "vtk_records" when `extras.vtk`.
std::string result_json(const RunResult& r, bool with_series = true, const ResultExtras& extras = {});
// Writes DIR/result.json and, when there are records, DIR/<kind>.csv; returns the paths written.
// Throws std::runtime_error naming the file.
std::vector<std::string> write_result_dir(const std::string& dir, const RunResult& r);

}  // namespace pendular::experiments
