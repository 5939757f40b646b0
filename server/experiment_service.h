// ExperimentService: translates experiment RPCs to the store and the job
// queue. Submits are validated field by field and are idempotent by key.
#pragma once

#include <memory>
#include <string>

#include "auth.h"
#include "experiment_spec.h"
#include "job_queue.h"
#include "pendular/v1/experiments.grpc.pb.h"
#include "store.h"
#include "watch_hub.h"

namespace pendular::server {

// Bounds on request sizes, each named in the error that enforces it.
inline constexpr int kMaxCampaignValues = 1000;   // values in each of a campaign's theta, suctions, confining, seeds
inline constexpr int kMaxMergedCampaigns = 1000;  // GetCampaignSummary.merge_campaign_ids
inline constexpr std::size_t kMaxIdBytes = 64;    // job and campaign ids (pendulard's are 14)
inline constexpr std::size_t kMaxKeyBytes = 256;  // idempotency keys

// The service's settings beyond the spec limits.
struct ServiceOptions {
  std::string data_dir;  // named in "disk full" errors
  int max_watchers = 256;
  // pendulard --tokens: callers see and cancel only their own jobs and campaigns (admins all).
  // Null: no tokens, every caller sees everything (the loopback default).
  std::shared_ptr<const TokenTable> tokens;
};

// Every RPC is answered with a status, never an exception: store faults map
// through store_status (disk full, damage), anything else to INTERNAL.
// WatchJob uses gRPC's callback API (no thread per stream, see WatchHub).
class ExperimentServiceImpl final
    : public pendular::v1::ExperimentService::WithCallbackMethod_WatchJob<pendular::v1::ExperimentService::Service> {
 public:
  ExperimentServiceImpl(Store& store, JobQueue& queue, ExperimentLimits limits, ServiceOptions options = {});
  ~ExperimentServiceImpl() override;
  // Ends open WatchJob streams: called when the daemon starts to stop.
  void stop_streams();

  grpc::Status SubmitExperiment(grpc::ServerContext*, const pendular::v1::SubmitExperimentRequest*,
                                pendular::v1::SubmitExperimentResponse*) override;
  grpc::Status SubmitCampaign(grpc::ServerContext*, const pendular::v1::SubmitCampaignRequest*,
                              pendular::v1::SubmitCampaignResponse*) override;
  grpc::Status GetJob(grpc::ServerContext*, const pendular::v1::GetJobRequest*, pendular::v1::Job*) override;
  grpc::Status ListJobs(grpc::ServerContext*, const pendular::v1::ListJobsRequest*,
                        pendular::v1::ListJobsResponse*) override;
  grpc::ServerWriteReactor<pendular::v1::JobProgress>* WatchJob(grpc::CallbackServerContext*,
                                                                 const pendular::v1::WatchJobRequest*) override;
  grpc::Status CancelJob(grpc::ServerContext*, const pendular::v1::CancelJobRequest*, pendular::v1::Job*) override;
  grpc::Status GetResults(grpc::ServerContext*, const pendular::v1::GetResultsRequest*,
                          pendular::v1::GetResultsResponse*) override;
  grpc::Status GetCampaignSummary(grpc::ServerContext*, const pendular::v1::GetCampaignSummaryRequest*,
                                  pendular::v1::CampaignSummary*) override;

 private:
  grpc::Status submit_experiment(const Caller&, const pendular::v1::SubmitExperimentRequest*,
                                 pendular::v1::SubmitExperimentResponse*);
  grpc::Status submit_campaign(const Caller&, const pendular::v1::SubmitCampaignRequest*,
                               pendular::v1::SubmitCampaignResponse*);
  grpc::Status get_results(const Caller&, const pendular::v1::GetResultsRequest*, pendular::v1::GetResultsResponse*);
  grpc::Status campaign_summary(const Caller&, const pendular::v1::GetCampaignSummaryRequest*,
                                pendular::v1::CampaignSummary*);
  Caller caller(const grpc::ServerContextBase* ctx) const { return caller_of(*ctx, options_.tokens.get()); }

  Store& store_;
  JobQueue& queue_;
  ExperimentLimits limits_;
  ServiceOptions options_;
  std::unique_ptr<WatchHub> watchers_;
};

}  // namespace pendular::server
