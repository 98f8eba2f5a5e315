#include "engine/model/package_path.h"
#include "engine/core/atomic_file.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

namespace tb {
namespace {

namespace fs = std::filesystem;

bool IsDir(const fs::path& p) {
  std::error_code ec;
  return fs::is_directory(p, ec);
}

// The <name> of a package.xml, or "" when absent or unreadable. A plain text
// scan is enough: package.xml files are small and <name> is never nested.
std::string PackageXmlName(const fs::path& dir) {
  std::ifstream in(dir / "package.xml");
  if (!in) return "";
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  const size_t open = text.find("<name>");
  if (open == std::string::npos) return "";
  const size_t begin = open + 6;
  const size_t close = text.find("</name>", begin);
  if (close == std::string::npos) return "";
  std::string name = text.substr(begin, close - begin);
  const char* ws = " \t\r\n";
  name.erase(0, name.find_first_not_of(ws));
  name.erase(name.find_last_not_of(ws) + 1);
  return name;
}

// Looks for package `name` in or below `dir` (depth levels of subfolders).
std::string SearchUnder(const fs::path& dir, const std::string& name, int depth) {
  if (!IsDir(dir)) return "";
  if (PackageXmlName(dir) == name) return dir.string();
  if (IsDir(dir / name)) return (dir / name).string();
  if (depth <= 0) return "";
  std::error_code ec;
  fs::directory_iterator it(dir, fs::directory_options::skip_permission_denied, ec);
  if (ec) return "";
  for (const fs::directory_entry& entry : it) {
    std::error_code ec2;
    if (!entry.is_directory(ec2)) continue;
    const std::string base = entry.path().filename().string();
    if (base.empty() || base[0] == '.') continue;
    const std::string found = SearchUnder(entry.path(), name, depth - 1);
    if (!found.empty()) return found;
  }
  return "";
}

std::string SearchEnv(const char* var, const std::string& name) {
  const char* value = std::getenv(var);
  if (value == nullptr) return "";
  for (const std::string& dir : SplitSearchPath(value)) {
    const std::string found = SearchUnder(dir, name, 3);
    if (!found.empty()) return found;
  }
  return "";
}

fs::path UrdfFolder(const std::string& urdf_path) {
  std::error_code ec;
  fs::path p = fs::absolute(fs::path(urdf_path), ec);
  if (ec) p = fs::path(urdf_path);
  return p.parent_path();
}

std::string Normalised(const fs::path& p) {
  std::error_code ec;
  fs::path a = fs::absolute(p, ec);
  if (ec) a = p;
  return a.lexically_normal().string();
}

}  // namespace

std::vector<std::string> SplitSearchPath(const std::string& colon_separated) {
  std::vector<std::string> out;
  size_t start = 0;
  while (start <= colon_separated.size()) {
    size_t end = colon_separated.find(':', start);
    if (end == std::string::npos) end = colon_separated.size();
    if (end > start) out.push_back(colon_separated.substr(start, end - start));
    start = end + 1;
  }
  return out;
}

std::string FindPackageDirectory(const std::string& name, const std::string& urdf_path) {
  if (name.empty()) return "";
  std::string found = SearchEnv("TEACHBENCH_PACKAGE_PATH", name);
  if (found.empty()) found = SearchEnv("ROS_PACKAGE_PATH", name);
  if (!found.empty()) return Normalised(found);
  // Walk up from the URDF's folder: bundled robots find their own package.
  for (fs::path dir = UrdfFolder(urdf_path); !dir.empty(); dir = dir.parent_path()) {
    if (dir.filename() == name) return Normalised(dir);
    if (IsDir(dir / name)) return Normalised(dir / name);
    if (PackageXmlName(dir) == name) return Normalised(dir);
    if (dir == dir.parent_path()) break;
  }
  return "";
}

namespace {

// Whether normalised `path` lies inside normalised folder `root`.
bool Inside(const fs::path& path, const fs::path& root) {
  auto p = path.begin(), r = root.begin();
  for (; r != root.end(); ++r, ++p) {
    if (r->empty()) continue;  // a trailing separator
    if (p == path.end() || *p != *r) return false;
  }
  return true;
}

// The package a URDF belongs to: the nearest folder at or above it with a
// package.xml ("" when it is in none: a loose URDF's relative paths are the
// user's to choose).
fs::path PackageRootOf(const std::string& urdf_path) {
  for (fs::path dir = UrdfFolder(urdf_path); !dir.empty(); dir = dir.parent_path()) {
    if (Exists(dir / "package.xml")) return dir;
    if (dir == dir.parent_path()) break;
  }
  return {};
}

}  // namespace

ResolvedResource ResolveResourceUri(const std::string& uri, const std::string& urdf_path) {
  ResolvedResource r;
  const std::string kPackage = "package://";
  const std::string kFile = "file://";
  if (uri.rfind(kPackage, 0) == 0) {
    const std::string rest = uri.substr(kPackage.size());
    const size_t slash = rest.find('/');
    const std::string name = rest.substr(0, slash);
    if (name.empty() || slash == std::string::npos || slash + 1 >= rest.size()) {
      r.error = "malformed URI '" + uri + "' (expected package://NAME/path/to/file)";
      return r;
    }
    const std::string dir = FindPackageDirectory(name, urdf_path);
    if (dir.empty()) {
      r.error = "unknown package '" + name +
                "' (searched TEACHBENCH_PACKAGE_PATH, ROS_PACKAGE_PATH and the folders "
                "above the URDF; add the folder that contains '" + name +
                "' to TEACHBENCH_PACKAGE_PATH)";
      return r;
    }
    r.path = Normalised(fs::path(dir) / rest.substr(slash + 1));
    if (!Inside(fs::path(r.path), fs::path(Normalised(dir)))) {
      r.error = "leaves package '" + name + "' (" + Normalised(dir) + "): '" + uri +
                "' resolves to " + r.path + "; keep paths inside the package";
      r.path.clear();
      return r;
    }
    r.ok = true;
    return r;
  }
  std::string file = uri;
  if (uri.rfind(kFile, 0) == 0) {
    file = uri.substr(kFile.size());
  } else if (uri.find("://") != std::string::npos) {
    r.error = "unsupported URI scheme in '" + uri + "' (use package://, file:// or a path)";
    return r;
  }
  if (file.empty()) {
    r.error = "empty file name";
    return r;
  }
  const fs::path p(file);
  if (p.is_absolute()) {  // the user named the file: allowed anywhere
    r.ok = true;
    r.path = Normalised(p);
    return r;
  }
  r.path = Normalised(UrdfFolder(urdf_path) / p);
  const fs::path root = PackageRootOf(urdf_path);
  if (!root.empty() && !Inside(fs::path(r.path), fs::path(Normalised(root)))) {
    r.error = "relative path '" + file + "' leaves the URDF's package (" + Normalised(root) + "): it resolves to " +
              r.path + "; keep relative paths inside the package or give an absolute path";
    r.path.clear();
    return r;
  }
  r.ok = true;
  return r;
}

}  // namespace tb
