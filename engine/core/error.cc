#include "engine/core/error.h"

namespace tb {

void ThrowUserError(const std::string& file, const std::string& place, const std::string& what) {
  std::string msg = file;
  if (!place.empty()) msg += ": " + place;
  msg += ": " + what;
  // one line whatever the file held: a value quoted from it (a path, a key)
  // may carry line breaks, tabs or escape sequences
  for (char& c : msg)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
  throw UserError(msg);
}

}  // namespace tb
