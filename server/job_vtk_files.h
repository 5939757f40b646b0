// A job's VTK records as the daemon keeps them: DATA_DIR/vtk/JOB/ holds the files the run wrote
// and manifest.pb, each file's name, size and zlib CRC-32 (VtkManifestFile: the manifest with its
// own size and CRC-32). The manifest is written last, after the run succeeded: a directory
// without one is a run that did not finish, and is never served.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "pendular/v1/files.pb.h"

namespace pendular::server {

// A file of a job's records that is missing or does not match its manifest (or a manifest that is
// missing or damaged); what() names it and says what is wrong. Served as DATA_LOSS.
class VtkFilesLost : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// DATA_DIR/vtk/JOB.
std::string job_vtk_dir(const std::string& data_dir, const std::string& job_id);

// Reads back each of `files` (relative to `dir`), and writes the manifest of their sizes and
// CRC-32s into `dir` (write, fsync, rename). Throws std::runtime_error naming a file that cannot
// be read or the manifest that cannot be written (a full disk says so).
void keep_vtk_files(const std::string& dir, const std::string& job_id, const std::vector<std::string>& files);

// The manifest in `dir`, checked (its CRC-32, that it belongs to `job_id`, that its names stay
// inside the directory). Throws VtkFilesLost naming it when it is missing or damaged.
pendular::v1::VtkManifest read_vtk_manifest(const std::string& dir, const std::string& job_id);

// The path of one manifest entry, after checking the file on disk against it (size, CRC-32).
// Throws VtkFilesLost naming the file when it is missing, unreadable or does not match.
std::string checked_vtk_file(const std::string& dir, const pendular::v1::VtkFile& f);

// Why a job failed, for its error: a full disk while writing VTK records (io::WriteError with
// ENOSPC) says "disk full: DATA_DIR" and what to do; a VTK bound reached names the pendulard flag;
// anything else is e.what().
std::string vtk_write_failure(const std::exception& e, const std::string& data_dir);

// Removes `dir` and what it holds; best effort (a failure is logged, never thrown).
void remove_vtk_files(const std::string& dir);

}  // namespace pendular::server
