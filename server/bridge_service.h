// BridgeService: translates bridge RPCs to core/bridge and back. It checks
// every field first, so a bad request gets INVALID_ARGUMENT naming the field
// and its range, and core never sees it.
#pragma once

#include "pendular/v1/bridge.grpc.pb.h"

namespace pendular::server {

class BridgeServiceImpl final : public pendular::v1::BridgeService::Service {
 public:
  grpc::Status Solve(grpc::ServerContext*, const pendular::v1::SolveBridgeRequest*,
                     pendular::v1::SolveBridgeResponse*) override;
  grpc::Status AtDistance(grpc::ServerContext*, const pendular::v1::AtDistanceRequest*,
                          pendular::v1::AtDistanceResponse*) override;
  grpc::Status Rupture(grpc::ServerContext*, const pendular::v1::RuptureRequest*,
                       pendular::v1::RuptureResponse*) override;
  grpc::Status Sweep(grpc::ServerContext*, const pendular::v1::SweepRequest*,
                     pendular::v1::SweepResponse*) override;
  grpc::Status Compare(grpc::ServerContext*, const pendular::v1::CompareRequest*,
                       pendular::v1::CompareResponse*) override;
};

}  // namespace pendular::server
