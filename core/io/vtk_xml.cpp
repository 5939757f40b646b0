#include "io/vtk_xml.h"

#include <bit>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace pendular::io {
namespace {

const char* type_name(DataArray::Type t) {
  switch (t) {
    case DataArray::Type::Float64: return "Float64";
    case DataArray::Type::Int64: return "Int64";
    case DataArray::Type::Int32: return "Int32";
    case DataArray::Type::UInt32: return "UInt32";
    case DataArray::Type::UInt8: return "UInt8";
  }
  return "Float64";
}

// A binary DataArray body: base64 of [UInt64 byte count][values].
template <class T>
std::string encoded(const std::vector<T>& v) {
  const std::uint64_t bytes = v.size() * sizeof(T);
  std::string raw(sizeof bytes + bytes, '\0');
  std::memcpy(raw.data(), &bytes, sizeof bytes);
  if (bytes) std::memcpy(raw.data() + sizeof bytes, v.data(), bytes);
  return base64(raw.data(), raw.size());
}

std::string body(const DataArray& a) {
  switch (a.type) {
    case DataArray::Type::Float64: return encoded(a.f64);
    case DataArray::Type::Int64: return encoded(a.i64);
    case DataArray::Type::Int32: return encoded(a.i32);
    case DataArray::Type::UInt32: return encoded(a.u32);
    case DataArray::Type::UInt8: return encoded(a.u8);
  }
  return {};
}

// XML attribute text: the names written here are ours, but escape anyway.
std::string escaped(std::string_view s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

void append_array(std::string& out, const DataArray& a, std::size_t tuples, const char* where) {
  if (a.values() != tuples * static_cast<std::size_t>(a.components))
    throw std::invalid_argument(std::string("vtk: ") + where + " array '" + a.name + "' holds " +
                                std::to_string(a.values()) + " values, expected " +
                                std::to_string(tuples * static_cast<std::size_t>(a.components)));
  out += "        <DataArray type=\"";
  out += type_name(a.type);
  out += "\" Name=\"" + escaped(a.name) + "\"";
  if (a.components != 1) out += " NumberOfComponents=\"" + std::to_string(a.components) + "\"";
  if (std::string_view(where) == "field") out += " NumberOfTuples=\"" + std::to_string(tuples) + "\"";
  out += " format=\"binary\">\n          " + body(a) + "\n        </DataArray>\n";
}

DataArray raw_array(const char* name, DataArray::Type t, int components) {
  DataArray a;
  a.name = name;
  a.type = t;
  a.components = components;
  return a;
}

}  // namespace

std::size_t DataArray::values() const {
  switch (type) {
    case Type::Float64: return f64.size();
    case Type::Int64: return i64.size();
    case Type::Int32: return i32.size();
    case Type::UInt32: return u32.size();
    case Type::UInt8: return u8.size();
  }
  return 0;
}

std::string base64(const void* data, std::size_t bytes) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* p = static_cast<const unsigned char*>(data);
  std::string out;
  out.reserve((bytes + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 3 <= bytes; i += 3) {
    const unsigned v = (p[i] << 16) | (p[i + 1] << 8) | p[i + 2];
    out += k[(v >> 18) & 63];
    out += k[(v >> 12) & 63];
    out += k[(v >> 6) & 63];
    out += k[v & 63];
  }
  if (bytes - i == 1) {
    const unsigned v = p[i] << 16;
    out += k[(v >> 18) & 63];
    out += k[(v >> 12) & 63];
    out += "==";
  } else if (bytes - i == 2) {
    const unsigned v = (p[i] << 16) | (p[i + 1] << 8);
    out += k[(v >> 18) & 63];
    out += k[(v >> 12) & 63];
    out += k[(v >> 6) & 63];
    out += '=';
  }
  return out;
}

std::string unstructured_grid_xml(const UnstructuredPiece& piece) {
  if (piece.points.size() % 3 != 0) throw std::invalid_argument("vtk: points must hold 3 values each");
  const std::size_t npoints = piece.points.size() / 3, ncells = piece.types.size();
  if (piece.offsets.size() != ncells)
    throw std::invalid_argument("vtk: one offset per cell expected, got " + std::to_string(piece.offsets.size()) +
                                " for " + std::to_string(ncells) + " cells");
  if ((ncells ? static_cast<std::size_t>(piece.offsets.back()) : 0) != piece.connectivity.size())
    throw std::invalid_argument("vtk: the last offset must equal the connectivity length");
  for (std::int64_t c : piece.connectivity)
    if (c < 0 || static_cast<std::size_t>(c) >= npoints) throw std::invalid_argument("vtk: connectivity out of range");

  const bool little = std::endian::native == std::endian::little;
  std::string out;
  out += "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"";
  out += little ? "LittleEndian" : "BigEndian";
  out += "\" header_type=\"UInt64\">\n  <UnstructuredGrid>\n";
  if (!piece.field_data.empty()) {
    out += "    <FieldData>\n";
    for (const auto& a : piece.field_data) append_array(out, a, a.values() / static_cast<std::size_t>(a.components), "field");
    out += "    </FieldData>\n";
  }
  out += "    <Piece NumberOfPoints=\"" + std::to_string(npoints) + "\" NumberOfCells=\"" + std::to_string(ncells) + "\">\n";
  out += "      <PointData>\n";
  for (const auto& a : piece.point_data) append_array(out, a, npoints, "point");
  out += "      </PointData>\n      <CellData>\n";
  for (const auto& a : piece.cell_data) append_array(out, a, ncells, "cell");
  out += "      </CellData>\n      <Points>\n";
  DataArray pts = raw_array("Points", DataArray::Type::Float64, 3);
  pts.f64 = piece.points;
  append_array(out, pts, npoints, "point");
  out += "      </Points>\n      <Cells>\n";
  DataArray conn = raw_array("connectivity", DataArray::Type::Int64, 1);
  conn.i64 = piece.connectivity;
  append_array(out, conn, conn.i64.size(), "cells");
  DataArray offs = raw_array("offsets", DataArray::Type::Int64, 1);
  offs.i64 = piece.offsets;
  append_array(out, offs, ncells, "cells");
  DataArray types = raw_array("types", DataArray::Type::UInt8, 1);
  types.u8 = piece.types;
  append_array(out, types, ncells, "cells");
  out += "      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n";
  return out;
}

std::string pvd_xml(const std::vector<PvdEntry>& entries) {
  std::string out = "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n";
  char t[40];
  for (const auto& e : entries) {
    std::snprintf(t, sizeof t, "%.17g", e.timestep);
    out += "    <DataSet timestep=\"" + std::string(t) + "\" part=\"0\" file=\"" + escaped(e.file) + "\"";
    for (const auto& [k, v] : e.attributes) out += " " + k + "=\"" + escaped(v) + "\"";
    out += "/>\n";
  }
  out += "  </Collection>\n</VTKFile>\n";
  return out;
}

void write_file_atomically(const std::string& path, std::string_view text) {
  const std::string tmp = path + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) {
    const int e = errno;
    throw WriteError("vtk: cannot write " + tmp + ": " + std::strerror(e), e);
  }
  const std::size_t n = std::fwrite(text.data(), 1, text.size(), f);
  const int werr = n == text.size() ? 0 : errno;
  const bool flushed = std::fflush(f) == 0;
  const int ferr = flushed ? 0 : errno;
  const bool closed = std::fclose(f) == 0;
  if (n != text.size() || !flushed || !closed) {
    std::remove(tmp.c_str());
    const int e = werr ? werr : (ferr ? ferr : errno);
    throw WriteError("vtk: error writing " + path + ": " + std::strerror(e ? e : EIO), e ? e : EIO);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int e = errno;
    std::remove(tmp.c_str());
    throw WriteError("vtk: cannot rename " + tmp + " to " + path + ": " + std::strerror(e), e);
  }
}

}  // namespace pendular::io
