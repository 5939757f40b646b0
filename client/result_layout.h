// The one layout of an experiment's result, for `pendular results` (the daemon's jobs) and
// `pendular-run` (in-process runs) alike: the same CSV columns and the same JSON fields, written
// from the protobuf messages the daemon stores (ResultSummary, SeriesRow). JSON goes through a
// JSON library: numbers in shortest round-trip form, a NaN or infinity as null, strings escaped.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "pendular/v1/experiments.pb.h"

namespace pendular::client {

// The series columns of a result kind: a suction path (swcc) has its own short list; every other
// kind has every SeriesRow field, in the proto's order.
std::vector<std::string> series_columns(const std::string& kind);
// A header line, then one line per row. A non-finite number is an empty cell.
void write_series_csv(std::ostream& out, const std::string& kind, const std::vector<pendular::v1::SeriesRow>& rows);

// One message as a JSON object: every field, by its proto name.
std::string message_json(const google::protobuf::Message& m);
// {"kind": ..., "summary": {...}, "series": [{...}, ...]} (kind omitted when empty).
std::string result_json(const std::string& kind, const pendular::v1::ResultSummary& summary,
                        const std::vector<pendular::v1::SeriesRow>& rows, bool with_series = true);
// Reads what result_json wrote; false with `why` when it is not such a document.
bool parse_result_json(const std::string& text, std::string* kind, pendular::v1::ResultSummary* summary,
                       std::vector<pendular::v1::SeriesRow>* rows, std::string* why);

// Files of a result directory (pendular-run --out DIR): DIR/result.json and DIR/<kind>.csv.
std::string result_json_path(const std::string& dir);
std::string series_csv_path(const std::string& dir, const std::string& kind);
// Writes both (the CSV only when there are rows). Throws std::runtime_error naming the file.
void write_result_dir(const std::string& dir, const std::string& kind, const pendular::v1::ResultSummary& summary,
                      const std::vector<pendular::v1::SeriesRow>& rows);

}  // namespace pendular::client
