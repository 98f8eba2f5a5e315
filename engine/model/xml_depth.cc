#include "engine/model/xml_depth.h"

#include "engine/core/error.h"

namespace tb {

void CheckXmlDepth(const std::string& file, const std::string& xml, int max_depth, const std::string& a_what) {
  int depth = 0, line = 1;
  for (size_t i = 0; i + 1 < xml.size(); ++i) {
    const char c = xml[i];
    if (c == '\n') ++line;
    if (c != '<') {
      if (c == '/' && xml[i + 1] == '>' && depth > 0) --depth;  // <tag/>
      continue;
    }
    const char n = xml[i + 1];
    if (n == '/') {
      if (depth > 0) --depth;
    } else if (n == '!') {  // comment or CDATA: skip to its end
      const size_t end = xml.compare(i, 4, "<!--") == 0 ? xml.find("-->", i) : xml.find('>', i);
      if (end == std::string::npos) return;  // the parser reports the unterminated element
      for (size_t k = i; k < end; ++k) line += xml[k] == '\n';
      i = end;
    } else if (n != '?') {
      if (++depth > max_depth)
        ThrowUserError(file, "line " + std::to_string(line),
                       "elements nested more than " + std::to_string(max_depth) + " deep; this is not " + a_what);
    }
  }
}

}  // namespace tb
