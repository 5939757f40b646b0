// `pendular results ID --vtk DIR`: a job's VTK records (ResultFilesService.GetVtkFiles) into DIR.
// Each file is checked against the daemon's manifest (size, CRC-32) as it arrives; the files land
// in DIR only when every one arrived whole and the stream ended OK, so a failed fetch leaves DIR
// as it was.
#pragma once

#include <cstdint>
#include <string>

#include "rpc.h"

namespace pendular::client {

struct VtkFetched {
  std::string dir;
  int files = 0;
  std::int64_t bytes = 0;
};

// Throws CliError: the daemon's status through check() (DATA_LOSS naming the damaged file exits
// 1), kFailure for a file that arrived damaged or could not be written here.
VtkFetched fetch_vtk(const Connection& conn, const std::string& job_id, const std::string& dir);

}  // namespace pendular::client
