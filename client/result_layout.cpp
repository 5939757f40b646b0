#include "result_layout.h"

#include <google/protobuf/descriptor.h>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>
#include <stdexcept>

namespace pendular::client {

namespace pb = google::protobuf;
namespace v1 = pendular::v1;
using json = nlohmann::ordered_json;

namespace {

// The rows of a suction path: one per suction, the SWCC and the capillary stresses (Eq. 17, 18).
const std::vector<std::string> kSwccColumns = {
    "suction_pa", "saturation", "menisci",  "porosity",          "coordination",
    "p_pa",       "q_pa",       "p_cap_pa", "q_cap_pa",          "p_chi_pa",
    "p_gamma_pa", "p_cap_forces_pa",        "overlapping_menisci_fraction", "unbalanced", "pairs_without_bridge", "step"};

std::string shortest(double v) {
  if (!std::isfinite(v)) return "";
  char buf[64];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return ec == std::errc() ? std::string(buf, end) : std::string();
}

json field_json(const pb::Message& m, const pb::FieldDescriptor* f) {
  const pb::Reflection* r = m.GetReflection();
  switch (f->cpp_type()) {
    case pb::FieldDescriptor::CPPTYPE_DOUBLE: {
      const double v = r->GetDouble(m, f);
      return std::isfinite(v) ? json(v) : json(nullptr);
    }
    case pb::FieldDescriptor::CPPTYPE_FLOAT: {
      const double v = r->GetFloat(m, f);
      return std::isfinite(v) ? json(v) : json(nullptr);
    }
    case pb::FieldDescriptor::CPPTYPE_INT32: return r->GetInt32(m, f);
    case pb::FieldDescriptor::CPPTYPE_INT64: return r->GetInt64(m, f);
    case pb::FieldDescriptor::CPPTYPE_UINT32: return r->GetUInt32(m, f);
    case pb::FieldDescriptor::CPPTYPE_UINT64: return r->GetUInt64(m, f);
    case pb::FieldDescriptor::CPPTYPE_BOOL: return r->GetBool(m, f);
    case pb::FieldDescriptor::CPPTYPE_STRING: return r->GetString(m, f);
    default: return nullptr;  // no result message has enums, messages or lists
  }
}

json to_json_object(const pb::Message& m) {
  json o = json::object();
  const pb::Descriptor* d = m.GetDescriptor();
  for (int i = 0; i < d->field_count(); ++i) {
    const pb::FieldDescriptor* f = d->field(i);
    if (f->is_repeated() || f->cpp_type() == pb::FieldDescriptor::CPPTYPE_MESSAGE) continue;
    o[f->name()] = field_json(m, f);
  }
  return o;
}

bool from_json_object(const json& o, pb::Message* m, std::string* why) {
  if (!o.is_object()) {
    *why = "expected an object";
    return false;
  }
  const pb::Descriptor* d = m->GetDescriptor();
  const pb::Reflection* r = m->GetReflection();
  for (const auto& [key, value] : o.items()) {
    const pb::FieldDescriptor* f = d->FindFieldByName(key);
    if (!f || value.is_null()) continue;  // a field of a newer layout, or a non-finite number
    try {
      switch (f->cpp_type()) {
        case pb::FieldDescriptor::CPPTYPE_DOUBLE: r->SetDouble(m, f, value.get<double>()); break;
        case pb::FieldDescriptor::CPPTYPE_FLOAT: r->SetFloat(m, f, value.get<float>()); break;
        case pb::FieldDescriptor::CPPTYPE_INT32: r->SetInt32(m, f, value.get<std::int32_t>()); break;
        case pb::FieldDescriptor::CPPTYPE_INT64: r->SetInt64(m, f, value.get<std::int64_t>()); break;
        case pb::FieldDescriptor::CPPTYPE_UINT32: r->SetUInt32(m, f, value.get<std::uint32_t>()); break;
        case pb::FieldDescriptor::CPPTYPE_UINT64: r->SetUInt64(m, f, value.get<std::uint64_t>()); break;
        case pb::FieldDescriptor::CPPTYPE_BOOL: r->SetBool(m, f, value.get<bool>()); break;
        case pb::FieldDescriptor::CPPTYPE_STRING: r->SetString(m, f, value.get<std::string>()); break;
        default: break;
      }
    } catch (const json::exception&) {
      *why = "field " + key + " has the wrong type";
      return false;
    }
  }
  return true;
}

std::string cell(const v1::SeriesRow& row, const std::string& column) {
  const pb::FieldDescriptor* f = row.GetDescriptor()->FindFieldByName(column);
  if (!f) return "";
  const pb::Reflection* r = row.GetReflection();
  switch (f->cpp_type()) {
    case pb::FieldDescriptor::CPPTYPE_DOUBLE: return shortest(r->GetDouble(row, f));
    case pb::FieldDescriptor::CPPTYPE_INT64: return std::to_string(r->GetInt64(row, f));
    case pb::FieldDescriptor::CPPTYPE_INT32: return std::to_string(r->GetInt32(row, f));
    default: return field_json(row, f).dump();
  }
}

}  // namespace

std::vector<std::string> series_columns(const std::string& kind) {
  if (kind == "swcc") return kSwccColumns;
  std::vector<std::string> out;
  const pb::Descriptor* d = v1::SeriesRow::descriptor();
  for (int i = 0; i < d->field_count(); ++i) out.push_back(d->field(i)->name());
  return out;
}

void write_series_csv(std::ostream& out, const std::string& kind, const std::vector<v1::SeriesRow>& rows) {
  const auto cols = series_columns(kind);
  for (std::size_t i = 0; i < cols.size(); ++i) out << (i ? "," : "") << cols[i];
  out << "\n";
  for (const auto& row : rows) {
    for (std::size_t i = 0; i < cols.size(); ++i) out << (i ? "," : "") << cell(row, cols[i]);
    out << "\n";
  }
}

std::string message_json(const pb::Message& m) { return to_json_object(m).dump(); }

std::string result_json(const std::string& kind, const v1::ResultSummary& summary,
                        const std::vector<v1::SeriesRow>& rows, bool with_series) {
  json doc = json::object();
  if (!kind.empty()) doc["kind"] = kind;
  doc["summary"] = to_json_object(summary);
  if (with_series) {
    json series = json::array();
    for (const auto& r : rows) series.push_back(to_json_object(r));
    doc["series"] = std::move(series);
  }
  return doc.dump();
}

bool parse_result_json(const std::string& text, std::string* kind, v1::ResultSummary* summary,
                       std::vector<v1::SeriesRow>* rows, std::string* why) {
  const json doc = json::parse(text, nullptr, false);
  if (doc.is_discarded() || !doc.is_object() || !doc.contains("summary")) {
    *why = "not a result document (no \"summary\")";
    return false;
  }
  if (kind) *kind = doc.value("kind", std::string());
  if (!from_json_object(doc["summary"], summary, why)) return false;
  rows->clear();
  if (doc.contains("series")) {
    if (!doc["series"].is_array()) {
      *why = "\"series\" is not a list";
      return false;
    }
    for (const auto& r : doc["series"]) {
      v1::SeriesRow row;
      if (!from_json_object(r, &row, why)) return false;
      rows->push_back(std::move(row));
    }
  }
  return true;
}

std::string result_json_path(const std::string& dir) { return (std::filesystem::path(dir) / "result.json").string(); }

std::string series_csv_path(const std::string& dir, const std::string& kind) {
  return (std::filesystem::path(dir) / (kind + ".csv")).string();
}

void write_result_dir(const std::string& dir, const std::string& kind, const v1::ResultSummary& summary,
                      const std::vector<v1::SeriesRow>& rows) {
  std::filesystem::create_directories(dir);
  auto write = [](const std::string& path, const std::string& text) {
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    f << text;
    f.close();
    if (!f) throw std::runtime_error("cannot write " + path);
  };
  write(result_json_path(dir), result_json(kind, summary, rows) + "\n");
  if (!rows.empty()) {
    std::ostringstream csv;
    write_series_csv(csv, kind, rows);
    write(series_csv_path(dir, kind), csv.str());
  }
}

}  // namespace pendular::client
