// The few pieces of VTK's XML file format (https://vtk.org/wp-content/uploads/2015/04/file-formats.pdf)
// that Pendular writes: UnstructuredGrid pieces whose arrays are inline base64 "binary" (raw
// little- or big-endian values after a UInt64 byte count, uncompressed), and ParaView's .pvd
// collection. ParaView and VTK's own readers read them without plug-ins.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace pendular::io {

// RFC 4648 base64 with padding.
std::string base64(const void* data, std::size_t bytes);

// One named array of a piece: `components` values per tuple, stored as `type` in the file.
struct DataArray {
  enum class Type { Float64, Int64, Int32, UInt32, UInt8 };
  std::string name;
  Type type = Type::Float64;
  int components = 1;
  std::vector<double> f64;         // Float64
  std::vector<std::int64_t> i64;   // Int64
  std::vector<std::int32_t> i32;   // Int32
  std::vector<std::uint32_t> u32;  // UInt32
  std::vector<std::uint8_t> u8;    // UInt8
  std::size_t values() const;
};

// VTK cell type codes used here.
inline constexpr std::uint8_t kVtkVertex = 1;
inline constexpr std::uint8_t kVtkLine = 3;

// An UnstructuredGrid piece: points (3 Float64 each), cells given by connectivity and end offsets
// (VTK's classic layout), per-point and per-cell arrays, and field data (one tuple per array).
struct UnstructuredPiece {
  std::vector<double> points;  // x0 y0 z0 x1 ...
  std::vector<std::int64_t> connectivity, offsets;
  std::vector<std::uint8_t> types;
  std::vector<DataArray> point_data, cell_data, field_data;
};

// The file's text. Throws std::invalid_argument if an array's length does not match its points or
// cells (a writer bug, never silently written).
std::string unstructured_grid_xml(const UnstructuredPiece& piece);

struct PvdEntry {
  double timestep = 0;  // ParaView's time value of this record
  std::string file;     // relative to the .pvd
  // Extra attributes of the DataSet element (ParaView reads timestep, part and file and ignores
  // the others; they are there for scripts): e.g. {"strain", "0.01"}.
  std::vector<std::pair<std::string, std::string>> attributes;
};
std::string pvd_xml(const std::vector<PvdEntry>& entries);

// A file or directory that could not be written, with the system's errno (ENOSPC: the disk is
// full), so that a caller can tell a full disk from another fault without reading the message.
class WriteError : public std::runtime_error {
 public:
  WriteError(const std::string& what, int error_number) : std::runtime_error(what), error_number_(error_number) {}
  int error_number() const { return error_number_; }

 private:
  int error_number_;
};

// Writes `text` to `path` through `path.tmp` and a rename, so that a reader never sees half a
// file. Throws WriteError naming the file and the system's reason (disk full, no such directory,
// ...).
void write_file_atomically(const std::string& path, std::string_view text);

}  // namespace pendular::io
