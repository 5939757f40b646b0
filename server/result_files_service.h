// ResultFilesService: the files a job leaves beside its results (its VTK records), streamed from
// the data directory after checking each against the job's manifest (job_vtk_files.h).
#pragma once

#include <memory>
#include <string>

#include "auth.h"
#include "pendular/v1/files.grpc.pb.h"
#include "store.h"

namespace pendular::server {

class ResultFilesServiceImpl final : public pendular::v1::ResultFilesService::Service {
 public:
  // `tokens` (pendulard --tokens): a caller gets only the files of their own jobs (admins any).
  ResultFilesServiceImpl(Store& store, std::string data_dir, std::shared_ptr<const TokenTable> tokens = nullptr)
      : store_(store), data_dir_(std::move(data_dir)), tokens_(std::move(tokens)) {}

  grpc::Status GetVtkFiles(grpc::ServerContext* ctx, const pendular::v1::GetVtkFilesRequest* req,
                           grpc::ServerWriter<pendular::v1::VtkFileChunk>* writer) override;

 private:
  grpc::Status get_vtk_files(grpc::ServerContext* ctx, const pendular::v1::GetVtkFilesRequest* req,
                             grpc::ServerWriter<pendular::v1::VtkFileChunk>* writer);

  Store& store_;
  const std::string data_dir_;
  std::shared_ptr<const TokenTable> tokens_;
};

}  // namespace pendular::server
