// An HDF5 file described without HDF5's headers, and its writer. HDF5 (and
// the ~25 libraries it pulls in: curl, TLS, Kerberos, LDAP, ...) lives in the
// module libtb_recording_hdf5.so, loaded on the first write, so a process that
// writes no HDF5 never loads it (start-up: about 9 ms less per process).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace tb {

struct Hdf5Attribute {
  enum class Kind { kString, kStrings, kInt, kDouble };
  std::string name;
  Kind kind = Kind::kString;
  std::string text;                // kString (UTF-8, variable length)
  std::vector<std::string> texts;  // kStrings: a 1-D array of them
  int64_t integer = 0;             // kInt (64-bit little-endian)
  double number = 0.0;             // kDouble (IEEE 64-bit little-endian)
};

struct Hdf5Dataset {
  enum class Type { kFloat64, kInt64, kString };
  std::string name;
  Type type = Type::kFloat64;
  int64_t rows = 0;
  int64_t cols = -1;               // -1: rank 1 (rows values), else rank 2, row-major
  std::vector<double> f64;         // kFloat64
  std::vector<int64_t> i64;        // kInt64
  std::vector<std::string> texts;  // kString (rank 1)
  std::vector<Hdf5Attribute> attributes;
};

struct Hdf5Group {
  std::string name;  // the root's is ignored
  std::vector<Hdf5Attribute> attributes;
  std::vector<Hdf5Dataset> datasets;
  std::vector<Hdf5Group> groups;
};

Hdf5Attribute Hdf5String(const std::string& name, const std::string& value);
Hdf5Attribute Hdf5Strings(const std::string& name, const std::vector<std::string>& values);
Hdf5Attribute Hdf5Int(const std::string& name, int64_t value);
Hdf5Attribute Hdf5Double(const std::string& name, double value);

// Writes `root` as the file's root group to `path` (truncated). UserError
// "PATH: cannot create HDF5 file ...", "PATH: WHAT: HDF5 write failed ..." or
// "teachbench: cannot load the HDF5 module ..." (the module's search:
// engine/core/module_loader.h, $TB_RECORDING_HDF5_MODULE).
void WriteHdf5File(const Hdf5Group& root, const std::string& path);

// The module's entry point: 0 written; 1 the file could not be created; 2 a
// write failed, `what` (a buffer of `what_size` bytes) naming the object.
using Hdf5WriteFunction = int (*)(const Hdf5Group* root, const char* path, char* what, int what_size);
constexpr const char* kHdf5WriteSymbol = "tb_recording_hdf5_write_v1";

}  // namespace tb
