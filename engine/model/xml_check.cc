#include "engine/model/xml_check.h"

#include <cstdio>

#include "engine/core/error.h"

namespace tb {

void CheckXmlUtf8(const std::string& file, const std::string& xml) {
  int line = 1;
  for (size_t i = 0; i < xml.size();) {
    const unsigned char c = static_cast<unsigned char>(xml[i]);
    if (c == '\n') ++line;
    const size_t n = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xE ? 3 : (c >> 3) == 0x1E ? 4 : 0;
    bool ok = n != 0 && i + n <= xml.size();
    for (size_t k = 1; ok && k < n; ++k) ok = (static_cast<unsigned char>(xml[i + k]) & 0xC0) == 0x80;
    if (!ok) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "0x%02X", unsigned(c));
      ThrowUserError(file, "line " + std::to_string(line), std::string("not UTF-8 text (byte ") + hex + "); save the file as UTF-8");
    }
    i += n;
  }
}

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
