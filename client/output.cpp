#include "output.h"

#include <google/protobuf/descriptor.h>
#include <google/protobuf/util/json_util.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <iomanip>
#include <optional>
#include <sstream>
#include <stdexcept>

namespace pendular::client {

namespace pb = google::protobuf;

Format parse_format(const std::string& s) {
  if (s == "table") return Format::table;
  if (s == "json") return Format::json;
  if (s == "csv") return Format::csv;
  throw std::invalid_argument("-o must be table, json or csv, got '" + s + "'");
}

namespace {

// An unset optional scalar (proto3 `optional`) means "not known": protobuf's printer leaves it
// out; to_json_with_nulls prints it as null, so a reader sees the field and that it has no value.
void add_nulls(const pb::Message& msg, nlohmann::ordered_json& j) {
  if (!j.is_object()) return;
  const pb::Descriptor* d = msg.GetDescriptor();
  const pb::Reflection* r = msg.GetReflection();
  for (int i = 0; i < d->field_count(); ++i) {
    const pb::FieldDescriptor* f = d->field(i);
    const std::string& name = f->name();
    if (f->cpp_type() == pb::FieldDescriptor::CPPTYPE_MESSAGE) {
      if (f->is_map()) continue;
      if (f->is_repeated()) {
        auto it = j.find(name);
        if (it == j.end() || !it->is_array()) continue;
        for (int k = 0; k < r->FieldSize(msg, f) && k < static_cast<int>(it->size()); ++k)
          add_nulls(r->GetRepeatedMessage(msg, f, k), (*it)[static_cast<std::size_t>(k)]);
      } else if (r->HasField(msg, f) && j.contains(name)) {
        add_nulls(r->GetMessage(msg, f), j[name]);
      }
      continue;
    }
    if (f->has_presence() && !f->is_repeated() && !f->real_containing_oneof() && !r->HasField(msg, f) &&
        !j.contains(name))
      j[name] = nullptr;
  }
}

}  // namespace

std::string to_json_with_nulls(const pb::Message& msg) {
  auto j = nlohmann::ordered_json::parse(to_json(msg));
  add_nulls(msg, j);
  return j.dump();
}

std::string to_json(const pb::Message& msg) {
  pb::util::JsonPrintOptions opts;
  opts.preserve_proto_field_names = true;
  opts.always_print_primitive_fields = true;
  opts.always_print_enums_as_ints = false;
  std::string out;
  auto st = pb::util::MessageToJsonString(msg, &out, opts);
  if (!st.ok()) throw std::runtime_error("cannot format JSON: " + std::string(st.message()));
  return out;
}

namespace {

// Shortest text that reads back to the same double.
std::string format_double(double v) {
  std::ostringstream s;
  s << std::setprecision(10) << v;
  return s.str();
}

std::string scalar_text(const pb::Message& msg, const pb::FieldDescriptor* f, int index) {
  const pb::Reflection* r = msg.GetReflection();
  const bool rep = f->is_repeated();
  switch (f->cpp_type()) {
    case pb::FieldDescriptor::CPPTYPE_DOUBLE:
      return format_double(rep ? r->GetRepeatedDouble(msg, f, index) : r->GetDouble(msg, f));
    case pb::FieldDescriptor::CPPTYPE_FLOAT:
      return format_double(rep ? r->GetRepeatedFloat(msg, f, index) : r->GetFloat(msg, f));
    case pb::FieldDescriptor::CPPTYPE_INT32:
      return std::to_string(rep ? r->GetRepeatedInt32(msg, f, index) : r->GetInt32(msg, f));
    case pb::FieldDescriptor::CPPTYPE_INT64:
      return std::to_string(rep ? r->GetRepeatedInt64(msg, f, index) : r->GetInt64(msg, f));
    case pb::FieldDescriptor::CPPTYPE_UINT32:
      return std::to_string(rep ? r->GetRepeatedUInt32(msg, f, index) : r->GetUInt32(msg, f));
    case pb::FieldDescriptor::CPPTYPE_UINT64:
      return std::to_string(rep ? r->GetRepeatedUInt64(msg, f, index) : r->GetUInt64(msg, f));
    case pb::FieldDescriptor::CPPTYPE_BOOL:
      return (rep ? r->GetRepeatedBool(msg, f, index) : r->GetBool(msg, f)) ? "true" : "false";
    case pb::FieldDescriptor::CPPTYPE_ENUM:
      return (rep ? r->GetRepeatedEnum(msg, f, index) : r->GetEnum(msg, f))->name();
    case pb::FieldDescriptor::CPPTYPE_STRING:
      return rep ? r->GetRepeatedString(msg, f, index) : r->GetString(msg, f);
    case pb::FieldDescriptor::CPPTYPE_MESSAGE: {
      const pb::Message& sub = rep ? r->GetRepeatedMessage(msg, f, index) : r->GetMessage(msg, f);
      return to_json(sub);
    }
  }
  return {};
}

// Scalar fields flatten to one cell each; repeated fields to a ';'-joined cell.
// `unset`: the text of an unset optional field ("n/a" in tables, "" in CSV rows, which need every
// column); nullopt leaves the field out.
std::vector<std::pair<std::string, std::string>> cells(const pb::Message& msg,
                                                       const std::optional<std::string>& unset = std::nullopt) {
  std::vector<std::pair<std::string, std::string>> out;
  const pb::Descriptor* d = msg.GetDescriptor();
  const pb::Reflection* r = msg.GetReflection();
  for (int i = 0; i < d->field_count(); ++i) {
    const pb::FieldDescriptor* f = d->field(i);
    // An unset optional (proto3 `optional`) field means "not known": leave it out.
    if (f->has_presence() && !f->is_repeated() && !r->HasField(msg, f)) {
      if (unset) out.emplace_back(f->name(), *unset);
      continue;
    }
    std::string text;
    if (f->is_repeated()) {
      for (int k = 0; k < r->FieldSize(msg, f); ++k) {
        if (k) text += ';';
        text += scalar_text(msg, f, k);
      }
    } else {
      text = scalar_text(msg, f, 0);
    }
    out.emplace_back(f->name(), text);
  }
  return out;
}

std::string csv_escape(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += (c == '"') ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

}  // namespace

void print_message(const pb::Message& msg, Format fmt, std::ostream& out, const std::vector<std::string>& omit) {
  if (fmt == Format::json) {
    out << to_json(msg) << "\n";
    return;
  }
  auto row = cells(msg, fmt == Format::table ? std::optional<std::string>("n/a") : std::nullopt);
  row.erase(std::remove_if(row.begin(), row.end(),
                           [&](const auto& c) { return std::find(omit.begin(), omit.end(), c.first) != omit.end(); }),
            row.end());
  if (fmt == Format::csv) {
    for (std::size_t i = 0; i < row.size(); ++i) out << (i ? "," : "") << csv_escape(row[i].first);
    out << "\n";
    for (std::size_t i = 0; i < row.size(); ++i) out << (i ? "," : "") << csv_escape(row[i].second);
    out << "\n";
    return;
  }
  std::size_t w = 0;
  for (const auto& [k, v] : row) w = std::max(w, k.size());
  for (const auto& [k, v] : row) out << std::left << std::setw(static_cast<int>(w) + 2) << k << v << "\n";
}

void print_rows(const std::vector<const pb::Message*>& rows, Format fmt, std::ostream& out) {
  if (fmt == Format::json) {
    out << "[";
    for (std::size_t i = 0; i < rows.size(); ++i) out << (i ? "," : "") << to_json(*rows[i]);
    out << "]\n";
    return;
  }
  std::vector<std::vector<std::pair<std::string, std::string>>> table;
  for (const auto* m : rows) table.push_back(cells(*m, std::string(fmt == Format::table ? "n/a" : "")));
  if (table.empty()) {
    if (fmt == Format::table) out << "(none)\n";
    return;
  }
  const auto& head = table.front();
  if (fmt == Format::csv) {
    for (std::size_t i = 0; i < head.size(); ++i) out << (i ? "," : "") << csv_escape(head[i].first);
    out << "\n";
    for (const auto& row : table) {
      for (std::size_t i = 0; i < row.size(); ++i) out << (i ? "," : "") << csv_escape(row[i].second);
      out << "\n";
    }
    return;
  }
  std::vector<std::size_t> w(head.size());
  for (std::size_t i = 0; i < head.size(); ++i) w[i] = head[i].first.size();
  for (const auto& row : table)
    for (std::size_t i = 0; i < row.size() && i < w.size(); ++i) w[i] = std::max(w[i], row[i].second.size());
  for (std::size_t i = 0; i < head.size(); ++i) out << std::left << std::setw(static_cast<int>(w[i]) + 2) << head[i].first;
  out << "\n";
  for (const auto& row : table) {
    for (std::size_t i = 0; i < row.size() && i < w.size(); ++i)
      out << std::left << std::setw(static_cast<int>(w[i]) + 2) << row[i].second;
    out << "\n";
  }
}

}  // namespace pendular::client
