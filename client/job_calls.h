// The experiment service's calls that several commands make: a job, its results (every page), a
// campaign's jobs, a campaign's summary. Each throws CliError as check() does.
#pragma once

#include <string>
#include <vector>

#include "pendular/v1/experiments.grpc.pb.h"
#include "rpc.h"

namespace pendular::client {

pendular::v1::Job get_job(const Connection& conn, const std::string& id);
// Every series row of a job's results (all pages); its summary too when `summary` is given.
std::vector<pendular::v1::SeriesRow> job_series(const Connection& conn, const std::string& id,
                                                pendular::v1::ResultSummary* summary = nullptr);
// A job's result summary alone (one series row is fetched with it, and dropped).
pendular::v1::ResultSummary job_summary(const Connection& conn, const std::string& id);
std::vector<pendular::v1::Job> campaign_jobs(const Connection& conn, const std::string& campaign_id);
pendular::v1::CampaignSummary campaign_summary(const Connection& conn, const std::string& campaign_id,
                                               const std::vector<std::string>& merge = {});

}  // namespace pendular::client
