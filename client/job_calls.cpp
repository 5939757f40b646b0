#include "job_calls.h"

namespace pendular::client {

namespace v1 = pendular::v1;

namespace {
std::unique_ptr<v1::ExperimentService::Stub> stub(const Connection& conn) {
  return v1::ExperimentService::NewStub(conn.channel);
}
}  // namespace

v1::Job get_job(const Connection& conn, const std::string& id) {
  v1::GetJobRequest req;
  req.set_id(id);
  v1::Job j;
  auto c = conn.context();
  check(stub(conn)->GetJob(c.get(), req, &j), conn);
  return j;
}

std::vector<v1::SeriesRow> job_series(const Connection& conn, const std::string& id, v1::ResultSummary* summary) {
  std::vector<v1::SeriesRow> rows;
  std::string token;
  do {
    v1::GetResultsRequest req;
    req.set_id(id);
    req.set_page_token(token);
    v1::GetResultsResponse resp;
    auto c = conn.context();
    check(stub(conn)->GetResults(c.get(), req, &resp), conn);
    if (summary) *summary = resp.summary();
    rows.insert(rows.end(), resp.series().begin(), resp.series().end());
    token = resp.next_page_token();
  } while (!token.empty());
  return rows;
}

v1::ResultSummary job_summary(const Connection& conn, const std::string& id) {
  v1::GetResultsRequest req;
  req.set_id(id);
  req.set_page_size(1);
  v1::GetResultsResponse resp;
  auto c = conn.context();
  check(stub(conn)->GetResults(c.get(), req, &resp), conn);
  return resp.summary();
}

std::vector<v1::Job> campaign_jobs(const Connection& conn, const std::string& campaign_id) {
  std::vector<v1::Job> all;
  std::string token;
  do {
    v1::ListJobsRequest req;
    req.set_campaign_id(campaign_id);
    req.set_page_size(1000);
    req.set_page_token(token);
    v1::ListJobsResponse resp;
    auto c = conn.context();
    check(stub(conn)->ListJobs(c.get(), req, &resp), conn);
    all.insert(all.end(), resp.jobs().begin(), resp.jobs().end());
    token = resp.next_page_token();
  } while (!token.empty());
  return all;
}

v1::CampaignSummary campaign_summary(const Connection& conn, const std::string& campaign_id,
                                     const std::vector<std::string>& merge) {
  v1::GetCampaignSummaryRequest req;
  req.set_campaign_id(campaign_id);
  for (const auto& m : merge) req.add_merge_campaign_ids(m);
  v1::CampaignSummary s;
  auto c = conn.context();
  check(stub(conn)->GetCampaignSummary(c.get(), req, &s), conn);
  return s;
}

}  // namespace pendular::client
