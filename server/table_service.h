// TableService: translates table RPCs to the TableCache and core/tables.
#pragma once

#include <string>

#include "pendular/v1/tables.grpc.pb.h"
#include "table_cache.h"

namespace pendular::server {

class TableServiceImpl final : public pendular::v1::TableService::Service {
 public:
  // `scratch_dir` is where exports are written before they are sent.
  TableServiceImpl(TableCache& cache, Store& store, std::string scratch_dir)
      : cache_(cache), store_(store), scratch_dir_(std::move(scratch_dir)) {}

  grpc::Status BuildTable(grpc::ServerContext*, const pendular::v1::BuildTableRequest*,
                          grpc::ServerWriter<pendular::v1::BuildTableEvent>*) override;
  grpc::Status ListTables(grpc::ServerContext*, const pendular::v1::ListTablesRequest*,
                          pendular::v1::ListTablesResponse*) override;
  grpc::Status QueryTable(grpc::ServerContext*, const pendular::v1::QueryTableRequest*,
                          pendular::v1::QueryTableResponse*) override;
  grpc::Status ExportTable(grpc::ServerContext*, const pendular::v1::ExportTableRequest*,
                           pendular::v1::ExportTableResponse*) override;

 private:
  grpc::Status list_tables(pendular::v1::ListTablesResponse* resp);

  TableCache& cache_;
  Store& store_;
  std::string scratch_dir_;
};

// The core spec for a request, with defaults filled in (gamma 0.073 N/m, accuracy 1e-4).
tables::TableSpec from_proto(const pendular::v1::TableSpec& spec);

}  // namespace pendular::server
