// A bounded, deterministic fuzz driver (no libFuzzer needed): input i of a target is made from
// (seed, i) alone, so any finding is reproduced by its seed and index. Inputs run in a forked child
// process that the driver watches: a child that dies is a crash, one that takes longer than the
// per-input deadline is a hang (killed); either way the run goes on from the next input in a new
// child. The parent never touches gRPC or the targets, so forking is safe.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace pendular::fuzz {

// How one input ended.
struct Outcome {
  enum Kind {
    accepted,  // valid input, answered correctly
    rejected,  // an input fault, answered as one (INVALID_ARGUMENT, NOT_FOUND, a parse error, ...)
    bad,       // a finding: INTERNAL/UNKNOWN for an input fault, NaN in an OK answer, a spec that
               // passed validation and failed in the worker, a broken invariant
    known,     // a finding already reported to the module's owner (named in `what`), counted apart
  } kind = accepted;
  std::string what;  // for bad/known: what happened and the input, short
};

class Target {
 public:
  virtual ~Target() = default;
  // Runs once per child process before its first input (builds fixtures, starts servers).
  virtual void setup() {}
  virtual Outcome run(std::uint64_t seed, std::uint64_t index) = 0;
};

struct Report {
  std::string target;
  std::uint64_t inputs = 0, accepted = 0, rejected = 0, crashes = 0, hangs = 0, bad = 0, known = 0;
  double wall_s = 0;
  std::vector<std::string> findings;  // crashes, hangs and bad outcomes (the first 20), with their index
  std::vector<std::string> known_findings;  // the first 5 known ones
  std::map<std::string, std::uint64_t> known_by_kind;  // known findings by the first 60 characters
};

// Runs inputs [0, n) of the target made by `make` (called in each child), each within
// `deadline_s` (the first also within `setup_s` for setup).
Report run_target(const std::string& name, const std::function<std::unique_ptr<Target>()>& make, std::uint64_t seed,
                  std::uint64_t n, double deadline_s, double setup_s = 120);

// "target: N inputs, A accepted, R rejected, C crashes, H hangs, B bad, K known, T s".
std::string summary_line(const Report& r);

}  // namespace pendular::fuzz
