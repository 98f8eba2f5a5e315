#include "engine/recording/hdf5_file.h"

#include "engine/core/error.h"
#include "engine/core/module_loader.h"

namespace tb {

Hdf5Attribute Hdf5String(const std::string& name, const std::string& value) {
  return {name, Hdf5Attribute::Kind::kString, value, {}, 0, 0.0};
}
Hdf5Attribute Hdf5Strings(const std::string& name, const std::vector<std::string>& values) {
  return {name, Hdf5Attribute::Kind::kStrings, "", values, 0, 0.0};
}
Hdf5Attribute Hdf5Int(const std::string& name, int64_t value) {
  return {name, Hdf5Attribute::Kind::kInt, "", {}, value, 0.0};
}
Hdf5Attribute Hdf5Double(const std::string& name, double value) {
  return {name, Hdf5Attribute::Kind::kDouble, "", {}, 0, value};
}

namespace {

constexpr const char* kModuleName = "libtb_recording_hdf5.so";
constexpr const char* kModuleEnv = "TB_RECORDING_HDF5_MODULE";

}  // namespace

void WriteHdf5File(const Hdf5Group& root, const std::string& path) {
  const auto write = reinterpret_cast<Hdf5WriteFunction>(
      ModuleSymbolOnce(kModuleName, kModuleEnv, TB_RECORDING_HDF5_MODULE, kHdf5WriteSymbol, "HDF5"));
  char what[512] = "";
  switch (write(&root, path.c_str(), what, static_cast<int>(sizeof what))) {
    case 0: return;
    case 1: ThrowUserError(path, "", "cannot create HDF5 file (folder not writable?)");
    default: ThrowUserError(path, what, "HDF5 write failed (disk full or not writable?)");
  }
}

}  // namespace tb
