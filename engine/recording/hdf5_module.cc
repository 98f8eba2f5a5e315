// The HDF5 module (libtb_recording_hdf5.so): writes an Hdf5Group tree with
// HDF5's C API. The only file that includes hdf5.h; loaded by WriteHdf5File
// on the first HDF5 write (hdf5_file.h).
#include <hdf5.h>

#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "engine/recording/hdf5_file.h"

namespace tb {
namespace {

// Owns one HDF5 identifier.
class H5Id {
 public:
  H5Id(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  ~H5Id() {
    if (id_ >= 0) close_(id_);
  }
  H5Id(const H5Id&) = delete;
  H5Id& operator=(const H5Id&) = delete;
  hid_t get() const { return id_; }
  bool ok() const { return id_ >= 0; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

// A failed write: what names the object.
struct WriteFailed {
  std::string what;
};

void Check(bool ok, const std::string& what) {
  if (!ok) throw WriteFailed{what};
}

// A variable-length UTF-8 string type.
hid_t StringType() {
  const hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, H5T_VARIABLE);
  H5Tset_cset(t, H5T_CSET_UTF8);
  return t;
}

// An attribute of `type` over `space` holding `data` (not written when empty).
void Attribute(hid_t obj, const std::string& name, hid_t file_type, hid_t mem_type, hid_t space, const void* data,
               bool empty) {
  const std::string what = "attribute " + name;
  H5Id attr(H5Acreate2(obj, name.c_str(), file_type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  Check(attr.ok(), what);
  if (!empty) Check(H5Awrite(attr.get(), mem_type, data) >= 0, what);
}

void WriteAttribute(hid_t obj, const Hdf5Attribute& a) {
  H5Id scalar(H5Screate(H5S_SCALAR), H5Sclose);
  switch (a.kind) {
    case Hdf5Attribute::Kind::kString: {
      H5Id type(StringType(), H5Tclose);
      const char* p = a.text.c_str();
      Attribute(obj, a.name, type.get(), type.get(), scalar.get(), &p, false);
      return;
    }
    case Hdf5Attribute::Kind::kStrings: {
      H5Id type(StringType(), H5Tclose);
      hsize_t n = a.texts.size();
      H5Id space(H5Screate_simple(1, &n, nullptr), H5Sclose);
      std::vector<const char*> ptrs;
      for (const std::string& v : a.texts) ptrs.push_back(v.c_str());
      Attribute(obj, a.name, type.get(), type.get(), space.get(), ptrs.data(), n == 0);
      return;
    }
    case Hdf5Attribute::Kind::kInt:
      Attribute(obj, a.name, H5T_STD_I64LE, H5T_NATIVE_INT64, scalar.get(), &a.integer, false);
      return;
    case Hdf5Attribute::Kind::kDouble:
      Attribute(obj, a.name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, scalar.get(), &a.number, false);
      return;
  }
}

void WriteDataset(hid_t parent, const Hdf5Dataset& d) {
  const std::string what = "dataset " + d.name;
  const bool rank1 = d.cols < 0;
  hsize_t dims[2] = {static_cast<hsize_t>(d.rows), static_cast<hsize_t>(rank1 ? 0 : d.cols)};
  const hsize_t count = dims[0] * (rank1 ? 1 : dims[1]);
  H5Id string_type(d.type == Hdf5Dataset::Type::kString ? StringType() : -1, H5Tclose);
  hid_t file_type = H5T_IEEE_F64LE, mem_type = H5T_NATIVE_DOUBLE;
  const void* data = d.f64.data();
  size_t have = d.f64.size();
  std::vector<const char*> ptrs;
  if (d.type == Hdf5Dataset::Type::kInt64) {
    file_type = H5T_STD_I64LE;
    mem_type = H5T_NATIVE_INT64;
    data = d.i64.data();
    have = d.i64.size();
  } else if (d.type == Hdf5Dataset::Type::kString) {
    file_type = mem_type = string_type.get();
    for (const std::string& s : d.texts) ptrs.push_back(s.c_str());
    data = ptrs.data();
    have = ptrs.size();
  }
  Check(have == count, what + " (its values do not fill its shape)");
  H5Id space(H5Screate_simple(rank1 ? 1 : 2, dims, nullptr), H5Sclose);
  H5Id ds(H5Dcreate2(parent, d.name.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose);
  Check(ds.ok(), what);
  if (count > 0) Check(H5Dwrite(ds.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) >= 0, what);
  for (const Hdf5Attribute& a : d.attributes) WriteAttribute(ds.get(), a);
}

void WriteGroup(hid_t g, const Hdf5Group& group) {
  for (const Hdf5Attribute& a : group.attributes) WriteAttribute(g, a);
  for (const Hdf5Dataset& d : group.datasets) WriteDataset(g, d);
  for (const Hdf5Group& child : group.groups) {
    H5Id c(H5Gcreate2(g, child.name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
    Check(c.ok(), "group " + child.name);
    WriteGroup(c.get(), child);
  }
}

}  // namespace
}  // namespace tb

extern "C" __attribute__((visibility("default"))) int tb_recording_hdf5_write_v1(const tb::Hdf5Group* root,
                                                                                const char* path, char* what,
                                                                                int what_size) {
  if (what_size > 0) what[0] = '\0';
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors become UserErrors, not stderr dumps
  try {
    tb::H5Id file(H5Fcreate(path, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose);
    if (!file.ok()) return 1;
    tb::WriteGroup(file.get(), *root);
    tb::Check(H5Fflush(file.get(), H5F_SCOPE_GLOBAL) >= 0, "flush");
    return 0;
  } catch (const tb::WriteFailed& e) {
    if (what_size > 0) std::snprintf(what, static_cast<size_t>(what_size), "%s", e.what.c_str());
    return 2;
  } catch (const std::exception& e) {  // out of memory: nothing crosses the C boundary
    if (what_size > 0) std::snprintf(what, static_cast<size_t>(what_size), "%s", e.what());
    return 2;
  }
}
