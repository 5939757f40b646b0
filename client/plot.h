// Plots through gnuplot (Debian's gnuplot-nox): the CLI writes the data and
// a script to a temporary directory and runs gnuplot on them.
#pragma once

#include <string>
#include <vector>

#include "pendular/v1/experiments.pb.h"

namespace pendular::client {

// q–εa and εv–εa curves of one triaxial job.
void plot_job(const std::string& job_id, const std::vector<pendular::v1::SeriesRow>& series, const std::string& out);
// Apparent cohesion and friction angle against θ, one curve per suction.
void plot_campaign(const pendular::v1::CampaignSummary& summary, const std::string& out);

}  // namespace pendular::client
