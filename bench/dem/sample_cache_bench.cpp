// sample_cache_bench [--particles N] [--thetas DEG,...] [--confining PA] [--suction PA]
//                    [--max-strain E] [--seed S] [--threads T]
// Wall time of a small campaign of wet triaxial tests (one sample and sigma3, one job per theta,
// wetting before_loading) run as a daemon runs it: once with every job preparing its own sample,
// once with a prepared-sample cache (experiments/sample_cache.h) in memory, so that the first job
// prepares and the others start from its sample. Both campaigns run in this one process, their jobs
// interleaved (theta 1 without, theta 1 with, theta 2 without, ...) so that a change of load on a
// shared machine hits both alike; the ratio of their totals is the saving. Prints per job its wall
// time, the part of it spent until the dry prepared sample was there (compaction and
// stabilisation, or the cache lookup: the time to the first wetting progress), where its sample
// came from, the totals, the ratio, and whether every job's series and summary are the same bits
// in both campaigns (they must be).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "experiments/triaxial.h"

namespace ex = pendular::experiments;

namespace {

struct Options {
  std::size_t particles = 500;
  std::vector<double> thetas = {20, 40, 60, 80};
  double confining_pa = 20e3, suction_pa = 20e3, max_strain = 0.05;
  std::uint64_t seed = 1;
  int threads = 1;
};

class MemoryCache final : public ex::SampleCache {
 public:
  std::optional<std::vector<std::uint8_t>> find(const std::string& key) override {
    auto it = entries_.find(key);
    return it == entries_.end() ? std::nullopt : std::optional(it->second);
  }
  void put(const std::string& key, const std::vector<std::uint8_t>& bytes) override { entries_[key] = bytes; }

 private:
  std::map<std::string, std::vector<std::uint8_t>> entries_;
};

std::vector<double> parse_list(const char* text) {
  std::vector<double> out;
  for (const char* p = text; *p;) {
    char* end = nullptr;
    out.push_back(std::strtod(p, &end));
    if (end == p) break;
    p = *end == ',' ? end + 1 : end;
  }
  return out;
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i];
    const char* v = argv[i + 1];
    if (k == "--particles") o.particles = std::strtoul(v, nullptr, 10);
    else if (k == "--thetas") o.thetas = parse_list(v);
    else if (k == "--confining") o.confining_pa = std::strtod(v, nullptr);
    else if (k == "--suction") o.suction_pa = std::strtod(v, nullptr);
    else if (k == "--max-strain") o.max_strain = std::strtod(v, nullptr);
    else if (k == "--seed") o.seed = std::strtoull(v, nullptr, 10);
    else if (k == "--threads") o.threads = std::atoi(v);
    else {
      std::fprintf(stderr, "unknown option %s\n", k.c_str());
      std::exit(2);
    }
  }
  return o;
}

ex::TriaxialSpec job(const Options& o, double theta_deg) {
  ex::TriaxialSpec t;
  t.preparation.sample.particles = o.particles;
  t.preparation.sample.seed = o.seed;
  t.confining_pa = o.confining_pa;
  t.max_axial_strain = o.max_strain;
  t.threads = o.threads;
  t.fluid.enabled = true;
  t.fluid.suction_pa = o.suction_pa;
  t.fluid.contact_angle_deg = theta_deg;
  t.wetting = ex::Wetting::before_loading;
  return t;
}

// The bits a job reports (series and summary), as bytes.
std::string bits(const ex::TriaxialResult& r) {
  std::string out(reinterpret_cast<const char*>(r.records.data()), r.records.size() * sizeof(ex::TriaxialRecord));
  out.append(reinterpret_cast<const char*>(&r.summary), sizeof r.summary);
  for (double x : {r.porosity_initial, r.preparation.porosity, r.preparation.p_pa, r.wet_initial.saturation})
    out.append(reinterpret_cast<const char*>(&x), sizeof x);
  for (std::int64_t n : {r.steps, r.stabilisation_steps, r.loading_steps, r.preparation.steps})
    out.append(reinterpret_cast<const char*>(&n), sizeof n);
  return out;
}

// Notes when the dry sample is there: the first progress of the wetting (or of the cached sample).
class PreparedClock final : public ex::Observer {
 public:
  std::chrono::steady_clock::time_point t0 = std::chrono::steady_clock::now();
  double prepared_s = -1;
  void on_progress(const ex::Progress& p) override {
    if (prepared_s < 0 && (p.phase == "wetting" || p.phase == "cached sample"))
      prepared_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
};

struct Campaign {
  const char* name;
  ex::SampleCache* cache;
  double total_s = 0, prepared_s = 0;
  std::vector<std::string> bits;
};

void run_job(const Options& o, double theta, Campaign& c) {
  PreparedClock clock;
  const ex::TriaxialResult r = ex::run_triaxial(job(o, theta), clock, c.cache);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - clock.t0).count();
  c.total_s += s;
  c.prepared_s += clock.prepared_s;
  c.bits.push_back(bits(r));
  std::printf("%-9s theta %5.1f deg: %7.2f s, dry sample after %6.2f s (%-6s)  steps before loading %lld, "
              "loading %lld\n",
              c.name, theta, s, clock.prepared_s, r.prepared_sample.empty() ? "own" : r.prepared_sample.c_str(),
              static_cast<long long>(r.preparation.steps + r.stabilisation_steps),
              static_cast<long long>(r.loading_steps));
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  std::printf("campaign: %zu particles, seed %llu, sigma3 %g Pa, suction %g Pa, %zu thetas, max axial strain %g, "
              "%d thread(s)\n",
              o.particles, static_cast<unsigned long long>(o.seed), o.confining_pa, o.suction_pa, o.thetas.size(),
              o.max_strain, o.threads);
  MemoryCache cache;
  Campaign without{"no cache", nullptr, 0, 0, {}}, with{"cache", &cache, 0, 0, {}};
  for (double theta : o.thetas) {
    run_job(o, theta, without);
    run_job(o, theta, with);
  }
  std::printf("total without cache: %.2f s (%.2f s of it until the dry samples were there)\n", without.total_s,
              without.prepared_s);
  std::printf("total with cache:    %.2f s (%.2f s)\n", with.total_s, with.prepared_s);
  std::printf("ratio with/without:  %.3f (saving %.1f %%)\n", with.total_s / without.total_s,
              100.0 * (1.0 - with.total_s / without.total_s));
  const bool same = without.bits == with.bits;
  std::printf("results identical (series and summary bits): %s\n", same ? "yes" : "NO");
  return same ? 0 : 1;
}
