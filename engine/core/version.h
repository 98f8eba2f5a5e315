// Program and file-format versions.
#pragma once

namespace tb {

// Version of the teachbench program ("0.1.0").
const char* ProgramVersion();

}  // namespace tb
