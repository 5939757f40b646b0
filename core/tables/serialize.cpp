// Versioned binary format of a table (little-endian):
//   "PNDLRTBL" | u32 format | str solver | spec | stats | domain | axes | column flags |
//   log d*_rupt per column | values per node (the interpolated quantities) | u64 FNV-1a of every
//   preceding byte.
// Only node data is stored; the Hermite data is recomputed by finalize() on load.
#include <bit>
#include <cmath>
#include <cstring>
#include <optional>

#include "tables/bridge_table.h"
#include "tables/fnv.h"
#include "tables/table_data.h"

namespace pendular::tables {
namespace {

constexpr char kMagic[8] = {'P', 'N', 'D', 'L', 'R', 'T', 'B', 'L'};

struct Writer {
  std::vector<std::uint8_t> b;
  void u8(std::uint8_t v) { b.push_back(v); }
  void u32(std::uint32_t v) {
    for (int i = 0; i < 4; ++i) b.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  void u64(std::uint64_t v) {
    for (int i = 0; i < 8; ++i) b.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  void i32(int v) { u32(static_cast<std::uint32_t>(v)); }
  void f64(double v) { u64(std::bit_cast<std::uint64_t>(v)); }
  void str(const std::string& s) {
    u32(static_cast<std::uint32_t>(s.size()));
    b.insert(b.end(), s.begin(), s.end());
  }
};

// Bounds-checked reader: after any failure every read returns 0 and ok stays false.
struct Reader {
  const std::uint8_t* p;
  std::size_t n, pos = 0;
  bool ok = true;
  bool need(std::size_t k) {
    if (!ok || n - pos < k) ok = false;
    return ok;
  }
  std::uint8_t u8() { return need(1) ? p[pos++] : 0; }
  // A flag byte: 0 or 1, anything else makes the blob invalid (it would not round-trip).
  bool bad_flag = false;
  bool flag() {
    const std::uint8_t v = u8();
    if (v > 1) ok = false, bad_flag = true;
    return v == 1;
  }
  std::uint32_t u32() {
    if (!need(4)) return 0;
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(p[pos++]) << (8 * i);
    return v;
  }
  std::uint64_t u64() {
    if (!need(8)) return 0;
    std::uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(p[pos++]) << (8 * i);
    return v;
  }
  int i32() { return static_cast<int>(u32()); }
  double f64() { return std::bit_cast<double>(u64()); }
  std::string str(std::size_t max) {
    const std::uint32_t len = u32();
    if (len > max || !need(len)) {
      ok = false;
      return {};
    }
    std::string s(reinterpret_cast<const char*>(p + pos), len);
    pos += len;
    return s;
  }
};

void put_axis(Writer& w, const detail::Axis& a) {
  w.u8(a.log_map ? 1 : 0);
  w.f64(a.lo);
  w.f64(a.hi);
  w.i32(a.n);
  w.f64(a.offset);
}
detail::Axis get_axis(Reader& r) {
  detail::Axis a;
  a.log_map = r.flag();
  a.lo = r.f64();
  a.hi = r.f64();
  a.n = r.i32();
  a.offset = r.f64();
  return a;
}

std::nullopt_t fail(std::string* error, const std::string& msg) {
  if (error) *error = msg;
  return std::nullopt;
}

}  // namespace

std::vector<std::uint8_t> BridgeTable::serialize() const {
  Writer w;
  const detail::TableData* t = data_.get();
  if (!t) return {};
  w.b.insert(w.b.end(), kMagic, kMagic + 8);
  w.u32(kTableFormatVersion);
  w.str(kBridgeSolverVersion);
  const TableSpec& s = t->spec;
  w.f64(s.theta_deg);
  w.f64(s.rmin_m);
  w.f64(s.rmax_m);
  w.u32(static_cast<std::uint32_t>(s.suctions_pa.size()));
  for (double u : s.suctions_pa) w.f64(u);
  w.f64(s.gamma_n_per_m);
  w.f64(s.rel_accuracy);
  w.u8(s.blanket ? 1 : 0);
  const BuildStats& st = t->stats;
  w.f64(st.build_s);
  w.u64(st.nodes);
  w.u64(st.columns);
  w.i32(st.nr);
  w.i32(st.nu);
  w.i32(st.ns);
  w.f64(st.max_rel_err);
  w.i32(st.validation_points);
  w.i32(st.refinements);
  w.i32(st.threads);
  w.u64(static_cast<std::uint64_t>(st.solves));
  w.u64(st.continued_columns);
  w.i32(st.masked_cells);
  w.i32(st.mixed_cells);
  w.i32(st.mask_points);
  w.i32(st.mask_mismatches);
  w.f64(st.mask_band_deg);
  w.f64(t->theta_rad);
  w.f64(t->ratio);
  w.f64(t->ustar_min);
  w.f64(t->ustar_max);
  w.f64(t->r_max);
  w.u32(static_cast<std::uint32_t>(t->ustar_lo.size()));
  for (double u : t->ustar_lo) w.f64(u);
  put_axis(w, t->ax_r);
  put_axis(w, t->ax_u);
  w.i32(t->ns);
  w.u32(detail::kOutputs);
  for (std::uint8_t c : t->column_built) w.u8(c);
  for (double v : t->log_rupture) w.f64(v);
  for (const auto& nv : t->values)
    for (double v : nv) w.f64(v);
  w.u64(detail::fnv1a64(w.b.data(), w.b.size()));
  return std::move(w.b);
}

std::optional<BridgeTable> BridgeTable::deserialize(const std::vector<std::uint8_t>& blob,
                                                    std::string* error) {
  return deserialize(blob.data(), blob.size(), error);
}

std::optional<BridgeTable> BridgeTable::deserialize(const std::uint8_t* data, std::size_t size,
                                                    std::string* error) {
  if (!data || size < 8 + 4 + 8) return fail(error, "table blob truncated (" + std::to_string(size) + " bytes)");
  if (std::memcmp(data, kMagic, 8) != 0) return fail(error, "not a bridge table (bad magic)");
  std::uint64_t stored = 0;
  for (int i = 0; i < 8; ++i) stored |= static_cast<std::uint64_t>(data[size - 8 + i]) << (8 * i);
  if (detail::fnv1a64(data, size - 8) != stored)
    return fail(error, "table blob corrupt (checksum mismatch)");
  Reader r{data, size - 8};
  r.pos = 8;
  const std::uint32_t fmt = r.u32();
  if (fmt != kTableFormatVersion)
    return fail(error, "table format version " + std::to_string(fmt) + ", this build reads " +
                           std::to_string(kTableFormatVersion));
  const std::string solver = r.str(256);
  if (r.ok && solver != kBridgeSolverVersion)
    return fail(error, "table built with solver " + solver + ", this build has " +
                           kBridgeSolverVersion);
  detail::TableData t;
  TableSpec& s = t.spec;
  s.theta_deg = r.f64();
  s.rmin_m = r.f64();
  s.rmax_m = r.f64();
  const std::uint32_t nsuc = r.u32();
  if (nsuc > 64) r.ok = false;
  for (std::uint32_t i = 0; i < nsuc && r.ok; ++i) s.suctions_pa.push_back(r.f64());
  s.gamma_n_per_m = r.f64();
  s.rel_accuracy = r.f64();
  s.blanket = r.flag();
  BuildStats& st = t.stats;
  st.build_s = r.f64();
  st.nodes = r.u64();
  st.columns = r.u64();
  st.nr = r.i32();
  st.nu = r.i32();
  st.ns = r.i32();
  st.max_rel_err = r.f64();
  st.validation_points = r.i32();
  st.refinements = r.i32();
  st.threads = r.i32();
  st.solves = static_cast<long long>(r.u64());
  st.continued_columns = r.u64();
  st.masked_cells = r.i32();
  st.mixed_cells = r.i32();
  st.mask_points = r.i32();
  st.mask_mismatches = r.i32();
  st.mask_band_deg = r.f64();
  t.theta_rad = r.f64();
  t.ratio = r.f64();
  t.ustar_min = r.f64();
  t.ustar_max = r.f64();
  t.r_max = r.f64();
  const std::uint32_t nlo = r.u32();
  if (nlo > 64) r.ok = false;
  for (std::uint32_t i = 0; i < nlo && r.ok; ++i) t.ustar_lo.push_back(r.f64());
  t.ax_r = get_axis(r);
  t.ax_u = get_axis(r);
  t.ns = r.i32();
  const std::uint32_t nout = r.u32();
  if (!r.ok) return fail(error, r.bad_flag ? "table blob has a flag byte other than 0 or 1" : "table blob truncated in its header");
  if (validate(s)) return fail(error, "table blob holds an invalid spec");
  if (nout != detail::kOutputs) return fail(error, "table blob has an unexpected output count");
  auto sane_axis = [](const detail::Axis& a) {
    return a.n >= 2 && a.n <= 100000 && std::isfinite(a.lo) && std::isfinite(a.hi) && a.hi > a.lo &&
           (a.offset == 0 || (a.log_map && a.offset == 1));
  };
  if (!sane_axis(t.ax_r) || !sane_axis(t.ax_u) || t.ns < 2 || t.ns > 100000)
    return fail(error, "table blob has an invalid grid");
  const std::size_t ncol = static_cast<std::size_t>(t.ax_r.n) * static_cast<std::size_t>(t.ax_u.n);
  const std::size_t nval = ncol * static_cast<std::size_t>(t.ns) * detail::kOutputs;
  if (ncol > (size - r.pos) || nval > (size - r.pos) / 8)
    return fail(error, "table blob truncated in its node data");
  t.column_built.resize(ncol);
  for (auto& c : t.column_built) c = r.flag() ? 1 : 0;
  t.log_rupture.resize(ncol);
  for (auto& v : t.log_rupture) v = r.f64();
  t.values.resize(ncol * static_cast<std::size_t>(t.ns));
  for (auto& nv : t.values)
    for (auto& v : nv) v = r.f64();
  if (!r.ok) return fail(error, r.bad_flag ? "table blob has a flag byte other than 0 or 1" : "table blob truncated in its node data");
  if (r.pos != size - 8) return fail(error, "table blob has trailing bytes");
  // The checksum guards against damage, not against a mis-written blob: node data must be finite,
  // or a lookup would answer a bridge with NaN.
  for (std::size_t c = 0; c < ncol; ++c) {
    if (!t.column_built[c]) continue;
    if (!std::isfinite(t.log_rupture[c])) return fail(error, "table blob holds a non-finite rupture distance");
    for (int k = 0; k < t.ns; ++k)
      for (double v : t.values[c * static_cast<std::size_t>(t.ns) + k])
        if (!std::isfinite(v)) return fail(error, "table blob holds non-finite node values");
  }
  // ... and plausible (|values| far beyond any bridge's would overflow the interpolation) ...
  for (std::size_t c = 0; c < ncol; ++c) {
    if (!t.column_built[c]) continue;
    if (!(t.log_rupture[c] >= -60 && t.log_rupture[c] <= 10))
      return fail(error, "table blob holds an implausible rupture distance");
    for (int k = 0; k < t.ns; ++k)
      for (double v : t.values[c * static_cast<std::size_t>(t.ns) + k])
        if (!(std::abs(v) <= 1e6)) return fail(error, "table blob holds implausible node values");
  }
  const BuildStats& bs = t.stats;
  if (!(bs.max_rel_err >= 0 && bs.max_rel_err <= 1) || !(bs.mask_band_deg >= 0 && bs.mask_band_deg <= 180) ||
      !std::isfinite(bs.build_s))
    return fail(error, "table blob holds invalid build statistics");
  // ... and the stored domain and axes must be those of its spec (they are a function of it).
  if (t.spec.blanket && !(t.ustar_max > 0 && t.ustar_max <= 2e4))
    return fail(error, "table blob holds an invalid domain");
  detail::TableData want;
  want.spec = t.spec;
  want.ax_r.n = t.ax_r.n;
  want.ax_u.n = t.ax_u.n;
  detail::set_domain(want, t.ustar_max);
  auto same_axis = [](const detail::Axis& a, const detail::Axis& b) {
    return a.log_map == b.log_map && a.lo == b.lo && a.hi == b.hi && a.n == b.n && a.offset == b.offset;
  };
  if (want.theta_rad != t.theta_rad || want.ratio != t.ratio || want.r_max != t.r_max ||
      want.ustar_lo != t.ustar_lo || want.ustar_min != t.ustar_min || want.ustar_max != t.ustar_max ||
      !same_axis(want.ax_r, t.ax_r) || !same_axis(want.ax_u, t.ax_u))
    return fail(error, "table blob's domain does not match its spec");
  detail::finalize(t);
  return BridgeTable(std::make_shared<const detail::TableData>(std::move(t)));
}

}  // namespace pendular::tables
