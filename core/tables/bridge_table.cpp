// BridgeTable queries: the lookup hot path and the domain checks.
#include "tables/bridge_table.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "tables/table_data.h"

namespace pendular::tables {
namespace {

std::string show(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", x);
  return buf;
}

const TableSpec& empty_spec() {
  static const TableSpec s;
  return s;
}
const BuildStats& empty_stats() {
  static const BuildStats s;
  return s;
}

}  // namespace

const char* to_string(LookupStatus s) noexcept {
  switch (s) {
    case LookupStatus::bridge: return "bridge";
    case LookupStatus::no_bridge: return "no_bridge";
    case LookupStatus::out_of_domain: return "out_of_domain";
    case LookupStatus::no_admissible_bridge: return "no_admissible_bridge";
  }
  return "unknown";
}

BridgeTable::BridgeTable() = default;
BridgeTable::BridgeTable(std::shared_ptr<const detail::TableData> d) : data_(std::move(d)) {}

// BridgeTable::lookup is defined in interpolate.cpp, next to the kernels it inlines.

bool BridgeTable::in_domain(double r, double ustar) const noexcept {
  return data_ && detail::domain_contains(*data_, r, ustar, detail::kDomainTol);
}

std::optional<std::string> BridgeTable::domain_error(double r, double ustar) const {
  const detail::TableData* t = data_.get();
  if (!t) return std::string("the table is empty");
  if (in_domain(r, ustar)) return std::nullopt;
  if (std::isnan(r)) return std::string("r is NaN");
  if (std::isnan(ustar)) return std::string("ustar is NaN");
  if (r < 1) return "r = " + show(r) + " is below 1 (r = R2/R1 with R2 the larger radius)";
  if (t->spec.blanket) {
    if (r > t->r_max) return "r = " + show(r) + " outside the covered range [1, " + show(t->r_max) + "]";
    return "ustar = " + show(ustar) + " outside the covered range [0, " + show(t->ustar_max) + "]";
  }
  std::string ranges;
  double rmax_here = 0;
  for (double lo : t->ustar_lo) {
    ranges += (ranges.empty() ? "" : " U ") + std::string("[") + show(lo) + ", " +
              show(lo * t->ratio) + "]";
    if (ustar >= lo * (1 - detail::kDomainTol) && ustar <= lo * t->ratio * (1 + detail::kDomainTol))
      rmax_here = std::max(rmax_here, ustar / lo);
  }
  if (rmax_here == 0) return "ustar = " + show(ustar) + " outside the covered range " + ranges;
  return "r = " + show(r) + " outside the covered range [1, " + show(rmax_here) +
         "] at ustar = " + show(ustar) + " (a pair with R2 = ustar gamma / u_c reaches r <= R2 / rmin)";
}

double BridgeTable::rupture_distance(double r, double ustar) const noexcept {
  const detail::TableData* t = data_.get();
  if (!t || !detail::domain_contains(*t, r, ustar, detail::kDomainTol)) return 0;
  // Through the lookup's own path, so that the value is bit-identical to its rupture test.
  double dr = 0;
  return detail::rupture_at(*t, r, ustar, &dr) ? dr : 0;
}

bool BridgeTable::contact_admissible(double r, double ustar) const noexcept {
  return lookup_force(r, ustar, 0.0).status == LookupStatus::bridge;
}

const TableSpec& BridgeTable::spec() const { return data_ ? data_->spec : empty_spec(); }
const BuildStats& BridgeTable::stats() const { return data_ ? data_->stats : empty_stats(); }
std::size_t BridgeTable::nodes() const noexcept { return data_ ? data_->stats.nodes : 0; }
double BridgeTable::ustar_min() const noexcept { return data_ ? data_->ustar_min : 0; }
double BridgeTable::ustar_max() const noexcept { return data_ ? data_->ustar_max : 0; }
double BridgeTable::r_max() const noexcept { return data_ ? data_->r_max : 1; }

}  // namespace pendular::tables
