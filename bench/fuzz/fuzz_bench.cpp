// The long fuzz run: many more inputs per target than the test suite's bounded run, same targets
// and driver (tests/fuzz). Prints one line per target and its findings; exit 1 if any crash, hang
// or bad outcome. Deterministic: --seed and the input index reproduce an input.
//   fuzz_bench [--target all|table_deserialize|spec_json|rpc] [--inputs N] [--seed S] [--deadline SEC]
#include <CLI/CLI.hpp>

#include <cstdio>

#include "driver.h"
#include "targets.h"

int main(int argc, char** argv) {
  CLI::App app{"fuzz_bench: long deterministic fuzz runs of the table deserializer, the spec JSON path and the RPCs"};
  std::string target = "all";
  std::uint64_t inputs = 20000, seed = 7;
  double deadline = 90;
  app.add_option("--target", target, "all, table_deserialize, spec_json or rpc")
      ->check(CLI::IsMember({"all", "table_deserialize", "spec_json", "rpc"}))
      ->capture_default_str();
  app.add_option("--inputs", inputs, "inputs per target")->check(CLI::Range(1, 100000000))->capture_default_str();
  app.add_option("--seed", seed, "run seed (input i is made from seed and i)")->capture_default_str();
  app.add_option("--deadline", deadline, "per-input deadline, s")->check(CLI::Range(1.0, 3600.0))->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  using Make = std::unique_ptr<pendular::fuzz::Target> (*)();
  const std::pair<const char*, Make> all[] = {
      {"table_deserialize", pendular::fuzz::make_table_deserialize_target},
      {"spec_json", pendular::fuzz::make_spec_json_target},
      {"rpc", pendular::fuzz::make_rpc_target},
  };
  bool clean = true;
  std::printf("seed %llu, %llu inputs per target, deadline %.0f s per input\n", static_cast<unsigned long long>(seed),
              static_cast<unsigned long long>(inputs), deadline);
  for (const auto& [name, make] : all) {
    if (target != "all" && target != name) continue;
    const auto r = pendular::fuzz::run_target(name, make, seed, inputs, deadline);
    std::printf("%s\n", pendular::fuzz::summary_line(r).c_str());
    for (const auto& f : r.findings) std::printf("  finding: %s\n", f.c_str());
    for (const auto& [kind, count] : r.known_by_kind)
      std::printf("  known, %llu x: %s...\n", static_cast<unsigned long long>(count), kind.c_str());
    for (const auto& k : r.known_findings) std::printf("  known: %s\n", k.c_str());
    std::fflush(stdout);
    clean = clean && r.crashes == 0 && r.hangs == 0 && r.bad == 0;
  }
  return clean ? 0 : 1;
}
