#include "mutate.h"

#include <google/protobuf/descriptor.h>
#include <google/protobuf/reflection.h>

#include <cmath>
#include <limits>

namespace pendular::fuzz {

namespace pb = google::protobuf;

namespace {

std::uint64_t below(Rng& rng, std::uint64_t n) { return n == 0 ? 0 : rng() % n; }
bool chance(Rng& rng, int percent) { return static_cast<int>(below(rng, 100)) < percent; }

void set_scalar(pb::Message& m, const pb::FieldDescriptor* f, Rng& rng, const std::vector<std::string>& words,
                int index) {
  const pb::Reflection* r = m.GetReflection();
  const bool rep = f->is_repeated();
  switch (f->cpp_type()) {
    case pb::FieldDescriptor::CPPTYPE_DOUBLE: {
      const double v = interesting_double(rng);
      rep ? r->SetRepeatedDouble(&m, f, index, v) : r->SetDouble(&m, f, v);
      break;
    }
    case pb::FieldDescriptor::CPPTYPE_FLOAT: {
      const float v = static_cast<float>(interesting_double(rng));
      rep ? r->SetRepeatedFloat(&m, f, index, v) : r->SetFloat(&m, f, v);
      break;
    }
    case pb::FieldDescriptor::CPPTYPE_INT32: {
      const auto v = static_cast<std::int32_t>(interesting_int(rng));
      rep ? r->SetRepeatedInt32(&m, f, index, v) : r->SetInt32(&m, f, v);
      break;
    }
    case pb::FieldDescriptor::CPPTYPE_INT64: {
      const auto v = interesting_int(rng);
      rep ? r->SetRepeatedInt64(&m, f, index, v) : r->SetInt64(&m, f, v);
      break;
    }
    case pb::FieldDescriptor::CPPTYPE_UINT32: {
      const auto v = static_cast<std::uint32_t>(interesting_int(rng));
      rep ? r->SetRepeatedUInt32(&m, f, index, v) : r->SetUInt32(&m, f, v);
      break;
    }
    case pb::FieldDescriptor::CPPTYPE_UINT64: {
      const auto v = static_cast<std::uint64_t>(interesting_int(rng));
      rep ? r->SetRepeatedUInt64(&m, f, index, v) : r->SetUInt64(&m, f, v);
      break;
    }
    case pb::FieldDescriptor::CPPTYPE_BOOL: {
      const bool v = chance(rng, 50);
      rep ? r->SetRepeatedBool(&m, f, index, v) : r->SetBool(&m, f, v);
      break;
    }
    case pb::FieldDescriptor::CPPTYPE_ENUM: {
      const auto* e = f->enum_type();
      const int v = e->value(static_cast<int>(below(rng, static_cast<std::uint64_t>(e->value_count()))))->number();
      rep ? r->SetRepeatedEnumValue(&m, f, index, v) : r->SetEnumValue(&m, f, v);
      break;
    }
    case pb::FieldDescriptor::CPPTYPE_STRING: {
      const std::string v = interesting_string(rng, words);
      rep ? r->SetRepeatedString(&m, f, index, v) : r->SetString(&m, f, v);
      break;
    }
    case pb::FieldDescriptor::CPPTYPE_MESSAGE:
      break;
  }
}

void add_element(pb::Message& m, const pb::FieldDescriptor* f, Rng& rng, const std::vector<std::string>& words,
                 int depth) {
  const pb::Reflection* r = m.GetReflection();
  if (f->cpp_type() == pb::FieldDescriptor::CPPTYPE_MESSAGE) {
    pb::Message* sub = r->AddMessage(&m, f);
    mutate(*sub, rng, 1 + static_cast<int>(below(rng, 3)), words);
    (void)depth;
    return;
  }
  switch (f->cpp_type()) {
    case pb::FieldDescriptor::CPPTYPE_DOUBLE: r->AddDouble(&m, f, 0); break;
    case pb::FieldDescriptor::CPPTYPE_FLOAT: r->AddFloat(&m, f, 0); break;
    case pb::FieldDescriptor::CPPTYPE_INT32: r->AddInt32(&m, f, 0); break;
    case pb::FieldDescriptor::CPPTYPE_INT64: r->AddInt64(&m, f, 0); break;
    case pb::FieldDescriptor::CPPTYPE_UINT32: r->AddUInt32(&m, f, 0); break;
    case pb::FieldDescriptor::CPPTYPE_UINT64: r->AddUInt64(&m, f, 0); break;
    case pb::FieldDescriptor::CPPTYPE_BOOL: r->AddBool(&m, f, false); break;
    case pb::FieldDescriptor::CPPTYPE_ENUM: r->AddEnumValue(&m, f, 0); break;
    case pb::FieldDescriptor::CPPTYPE_STRING: r->AddString(&m, f, ""); break;
    case pb::FieldDescriptor::CPPTYPE_MESSAGE: break;
  }
  set_scalar(m, f, rng, words, r->FieldSize(m, f) - 1);
}

void edit(pb::Message& m, Rng& rng, const std::vector<std::string>& words, int depth) {
  const pb::Descriptor* d = m.GetDescriptor();
  if (d->field_count() == 0) return;
  const pb::FieldDescriptor* f = d->field(static_cast<int>(below(rng, static_cast<std::uint64_t>(d->field_count()))));
  const pb::Reflection* r = m.GetReflection();
  if (chance(rng, 8)) {
    r->ClearField(&m, f);
    return;
  }
  if (f->is_repeated()) {
    const int n = r->FieldSize(m, f);
    const auto op = below(rng, 10);
    if (op < 4 || n == 0) {
      // Sometimes many elements: limits must hold for long lists too.
      const int add = chance(rng, 5) ? 100 + static_cast<int>(below(rng, 3000)) : 1 + static_cast<int>(below(rng, 3));
      for (int k = 0; k < add; ++k) add_element(m, f, rng, words, depth);
    } else if (op < 6) {
      r->RemoveLast(&m, f);
    } else if (f->cpp_type() == pb::FieldDescriptor::CPPTYPE_MESSAGE) {
      if (depth < 4) edit(*r->MutableRepeatedMessage(&m, f, static_cast<int>(below(rng, n))), rng, words, depth + 1);
    } else {
      set_scalar(m, f, rng, words, static_cast<int>(below(rng, static_cast<std::uint64_t>(n))));
    }
    return;
  }
  if (f->cpp_type() == pb::FieldDescriptor::CPPTYPE_MESSAGE) {
    if (depth < 4) edit(*r->MutableMessage(&m, f), rng, words, depth + 1);
    return;
  }
  set_scalar(m, f, rng, words, 0);
}

}  // namespace

double interesting_double(Rng& rng) {
  static const double edge[] = {0.0,
                                -0.0,
                                1.0,
                                -1.0,
                                0.5,
                                2.0,
                                1e-300,
                                -1e-300,
                                5e-324,
                                1e300,
                                -1e300,
                                std::numeric_limits<double>::max(),
                                std::numeric_limits<double>::lowest(),
                                std::numeric_limits<double>::quiet_NaN(),
                                std::numeric_limits<double>::infinity(),
                                -std::numeric_limits<double>::infinity(),
                                85.0,
                                89.999,
                                90.0,
                                1e-7,
                                0.1,
                                2e4,
                                1e8,
                                1e9};
  if (chance(rng, 40)) return edge[below(rng, sizeof edge / sizeof edge[0])];
  // Log-uniform over 1e-9 .. 1e9, either sign (positive mostly).
  const double mag = std::pow(10.0, -9.0 + 18.0 * static_cast<double>(below(rng, 1000000)) / 1e6);
  return chance(rng, 85) ? mag : -mag;
}

std::int64_t interesting_int(Rng& rng) {
  static const std::int64_t edge[] = {0,    1,   -1,    2,     49,     50,    64,       65,       1000,
                                      1001, 2000, 20000, 20001, 100000, 1 << 20, INT32_MAX, INT32_MIN,
                                      INT64_MAX, INT64_MIN};
  if (chance(rng, 50)) return edge[below(rng, sizeof edge / sizeof edge[0])];
  return static_cast<std::int64_t>(below(rng, 5000)) - 100;
}

std::string interesting_string(Rng& rng, const std::vector<std::string>& words) {
  const auto op = below(rng, 10);
  if (op < 5 && !words.empty()) return words[below(rng, words.size())];
  if (op < 6) return "";
  if (op < 7) return std::string(chance(rng, 50) ? 70000 : 300, 'x');  // long input echoed back?
  std::string s;
  const auto n = 1 + below(rng, 24);
  // Valid UTF-8 (proto3 strings must be): letters mostly, else any ASCII, or a two-byte character.
  for (std::uint64_t k = 0; k < n; ++k) {
    if (chance(rng, 80)) {
      s.push_back(static_cast<char>('a' + below(rng, 26)));
    } else if (chance(rng, 70)) {
      s.push_back(static_cast<char>(1 + below(rng, 127)));
    } else {
      s += "\xc3\xa9";  // e-acute
    }
  }
  return s;
}

void mutate(pb::Message& m, Rng& rng, int edits, const std::vector<std::string>& words) {
  for (int k = 0; k < edits; ++k) edit(m, rng, words, 0);
}

void mutate_bytes(std::string& b, Rng& rng, int edits) {
  for (int k = 0; k < edits; ++k) {
    const auto op = below(rng, 7);
    const std::size_t n = b.size();
    const std::size_t at = n ? below(rng, n) : 0;
    switch (op) {
      case 0:
        if (n) b[at] = static_cast<char>(b[at] ^ (1 << below(rng, 8)));
        break;
      case 1:
        if (n) b[at] = static_cast<char>(below(rng, 256));
        break;
      case 2: b.insert(b.begin() + static_cast<std::ptrdiff_t>(at), static_cast<char>(below(rng, 256))); break;
      case 3:
        if (n) b.erase(at, 1 + below(rng, 8));
        break;
      case 4:
        if (n) b.insert(at, b.substr(below(rng, n), 1 + below(rng, 16)));
        break;
      case 5:
        if (n) b.resize(below(rng, n));
        break;
      default: {
        static const char* tokens[] = {"NaN", "Infinity", "-Infinity", "1e999", "-0", "\"\"", "null", "[]", "{}", "9e18"};
        b.insert(at, tokens[below(rng, sizeof tokens / sizeof tokens[0])]);
      }
    }
  }
}

bool has_nan(const pb::Message& m) {
  const pb::Reflection* r = m.GetReflection();
  std::vector<const pb::FieldDescriptor*> fields;
  r->ListFields(m, &fields);
  for (const auto* f : fields) {
    const bool rep = f->is_repeated();
    const int n = rep ? r->FieldSize(m, f) : 1;
    for (int i = 0; i < n; ++i) {
      switch (f->cpp_type()) {
        case pb::FieldDescriptor::CPPTYPE_DOUBLE:
          if (std::isnan(rep ? r->GetRepeatedDouble(m, f, i) : r->GetDouble(m, f))) return true;
          break;
        case pb::FieldDescriptor::CPPTYPE_FLOAT:
          if (std::isnan(rep ? r->GetRepeatedFloat(m, f, i) : r->GetFloat(m, f))) return true;
          break;
        case pb::FieldDescriptor::CPPTYPE_MESSAGE:
          if (has_nan(rep ? r->GetRepeatedMessage(m, f, i) : r->GetMessage(m, f))) return true;
          break;
        default: break;
      }
    }
  }
  return false;
}

}  // namespace pendular::fuzz
