// What sets jobs apart on a figure: each job's facets (contact angle, suction, sigma3, particles,
// meniscus mode, seed) as printable strings with units; the facets every job shares go in the
// figure's title, the ones that differ in each curve's legend entry.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "pendular/v1/experiments.pb.h"

namespace pendular::client {

// (name, value) in a fixed order, e.g. ("θ", "20°"), ("u_c", "20 kPa"), ("σ3", "10 kPa"),
// ("particles", "2000"), ("menisci", "contacts_then_stretched"), ("seed", "1"). A dry job has
// "dry" for θ and u_c.
std::vector<std::pair<std::string, std::string>> job_facets(const pendular::v1::Job& job);

struct FigureLabels {
  std::string common;               // "θ = 20°, σ3 = 10 kPa, 2000 particles, …"
  std::vector<std::string> curves;  // per job: the facets that differ ("u_c = 20 kPa"), or its id
};
FigureLabels figure_labels(const std::vector<pendular::v1::Job>& jobs);

}  // namespace pendular::client
