// Wet-campaign figures (paper Section 4): capillary stresses along the triaxial paths of a campaign
// (Figs. 17 and 18) and failure points in total and in contact stresses (Fig. 19).
#pragma once

#include <string>
#include <vector>

#include "pendular/v1/experiments.pb.h"

namespace pendular::client {

struct CampaignJobSeries {
  pendular::v1::CampaignPoint point;
  std::vector<pendular::v1::SeriesRow> series;
};

// p_cap, q_cap (Eq. 17, kPa) and eta_cap = |q_cap / p_cap| against the axial strain, one curve per
// job (its theta and seed in the key). `jobs` are the campaign's jobs at one suction and sigma3.
// Throws CliError(kFailure) if there is nothing wet to draw.
void plot_campaign_capillary(const std::string& campaign_id, double suction_pa, double confining_pa,
                             const std::vector<CampaignJobSeries>& jobs, const std::string& out);
// Several suction paths (swcc jobs) on one figure: S_r against u_c (Fig. 9) and p_cap, p_chi,
// p_gamma against S_r (Fig. 16), one curve per job, labelled by `labels` (same order).
void plot_swcc_jobs(const std::vector<std::string>& labels, const std::vector<std::vector<pendular::v1::SeriesRow>>& series,
                    const std::string& out);
// q against p at failure: total stresses at the peak of q (left) and contact stresses at the largest
// q_cont / p_cont (right), one point set per theta, dry jobs apart.
void plot_campaign_failure(const pendular::v1::CampaignSummary& summary, const std::string& out);

}  // namespace pendular::client
