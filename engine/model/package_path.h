// Resolves the resource URIs found in URDF files (package://NAME/..., file://,
// relative and absolute paths) to absolute file paths, the way ROS tools do.
#pragma once

#include <string>
#include <vector>

namespace tb {

// Result of resolving one URI. When !ok, `error` says why in a phrase that a
// caller prefixes with file and element ("unknown package 'x' (searched ...)").
struct ResolvedResource {
  bool ok = false;
  std::string path;   // absolute, lexically normalised; set when ok
  std::string error;  // set when !ok
};

// Directory of package `name`, or "" when not found. Searched in order:
//  1. TEACHBENCH_PACKAGE_PATH, 2. ROS_PACKAGE_PATH (colon-separated lists of
//     directories; in each, DIR/NAME, or a directory up to 3 levels below DIR
//     whose package.xml has <name>NAME</name>),
//  3. the folders from `urdf_path`'s folder up to the filesystem root: a folder
//     called NAME, one with a child folder NAME, or one whose package.xml
//     declares NAME.
std::string FindPackageDirectory(const std::string& name, const std::string& urdf_path);

// Resolves `uri` as written in the URDF at `urdf_path`. Relative paths and
// file:// URIs with relative paths are taken relative to the URDF's folder.
// Does not check that the file exists beyond the package lookup.
ResolvedResource ResolveResourceUri(const std::string& uri, const std::string& urdf_path);

// Splits "a:b::c" into {"a", "b", "c"} (empty entries dropped).
std::vector<std::string> SplitSearchPath(const std::string& colon_separated);

}  // namespace tb
