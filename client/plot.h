// Plots through gnuplot (Debian's gnuplot-nox): the CLI writes the data and
// a script to a temporary directory and runs gnuplot on them.
#pragma once

#include <string>
#include <vector>

#include "pendular/v1/experiments.pb.h"

namespace pendular::client {

// q–εa and εv–εa curves of one triaxial job (kind swcc: its SWCC figure). title: what the run
// was (θ, u_c, σ3, particles), or empty for the job id alone.
void plot_job(const std::string& kind, const std::string& job_id, const std::vector<pendular::v1::SeriesRow>& series,
              const std::string& out, const std::string& title = "");

// Several triaxial runs on one figure (the paper's Figs. 13–14): q–εa and εv–εa, one colour per
// run, the legend below the panels. title: what the runs share; each label: what sets it apart.
struct TriaxialCurve {
  std::string label;
  std::vector<pendular::v1::SeriesRow> series;
};
void plot_triaxial_jobs(const std::string& title, const std::vector<TriaxialCurve>& curves, const std::string& out);
// Apparent cohesion and friction angle against θ, one curve per suction.
void plot_campaign(const pendular::v1::CampaignSummary& summary, const std::string& out);

}  // namespace pendular::client
