// ExperimentService: translates experiment RPCs to the store and the job
// queue. Submits are validated field by field and are idempotent by key.
#pragma once

#include "experiment_spec.h"
#include "job_queue.h"
#include "pendular/v1/experiments.grpc.pb.h"
#include "store.h"

namespace pendular::server {

class ExperimentServiceImpl final : public pendular::v1::ExperimentService::Service {
 public:
  ExperimentServiceImpl(Store& store, JobQueue& queue, ExperimentLimits limits)
      : store_(store), queue_(queue), limits_(limits) {}

  grpc::Status SubmitExperiment(grpc::ServerContext*, const pendular::v1::SubmitExperimentRequest*,
                                pendular::v1::SubmitExperimentResponse*) override;
  grpc::Status SubmitCampaign(grpc::ServerContext*, const pendular::v1::SubmitCampaignRequest*,
                              pendular::v1::SubmitCampaignResponse*) override;
  grpc::Status GetJob(grpc::ServerContext*, const pendular::v1::GetJobRequest*, pendular::v1::Job*) override;
  grpc::Status ListJobs(grpc::ServerContext*, const pendular::v1::ListJobsRequest*,
                        pendular::v1::ListJobsResponse*) override;
  grpc::Status WatchJob(grpc::ServerContext*, const pendular::v1::WatchJobRequest*,
                        grpc::ServerWriter<pendular::v1::JobProgress>*) override;
  grpc::Status CancelJob(grpc::ServerContext*, const pendular::v1::CancelJobRequest*, pendular::v1::Job*) override;
  grpc::Status GetResults(grpc::ServerContext*, const pendular::v1::GetResultsRequest*,
                          pendular::v1::GetResultsResponse*) override;
  grpc::Status GetCampaignSummary(grpc::ServerContext*, const pendular::v1::GetCampaignSummaryRequest*,
                                  pendular::v1::CampaignSummary*) override;

 private:
  Store& store_;
  JobQueue& queue_;
  ExperimentLimits limits_;
};

// Mohr–Coulomb fit of peak states, sigma1 = Kp sigma3 + 2 c sqrt(Kp), by
// least squares over (sigma3, sigma1) pairs. Needs two distinct sigma3.
struct MohrCoulomb {
  bool ok = false;
  double cohesion_pa = 0, friction_deg = 0, residual_pa = 0;
  // Standard error of friction_deg from the slope's (needs three or more peaks; else 0).
  double friction_stderr_deg = 0;
};
MohrCoulomb fit_mohr_coulomb(const std::vector<std::pair<double, double>>& sigma3_sigma1);
// The cohesion of each peak at a given friction angle, c_i = (sigma1 - Kp sigma3) / (2 sqrt Kp),
// Kp = (1 + sin phi) / (1 - sin phi): their mean and its standard error (0 for one peak).
// Domain: friction_deg in (0, 90), at least one peak; else ok = false.
struct CohesionAtFriction {
  bool ok = false;
  double mean_pa = 0, stderr_pa = 0;
};
CohesionAtFriction cohesion_at_friction(const std::vector<std::pair<double, double>>& sigma3_sigma1,
                                        double friction_deg);

}  // namespace pendular::server
