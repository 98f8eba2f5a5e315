#include "engine/core/error.h"

namespace tb {

void ThrowUserError(const std::string& file, const std::string& place, const std::string& what) {
  std::string msg = file;
  if (!place.empty()) msg += ": " + place;
  msg += ": " + what;
  throw UserError(msg);
}

}  // namespace tb
