#include "engine/model/xml_check.h"

#include <cstdio>
#include <string_view>

#include "engine/core/error.h"
#include "engine/model/mesh_text.h"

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
  auto skip_to = [&](size_t from, size_t to) {  // counts the lines up to `to`
    for (size_t k = from; k < to; ++k) line += xml[k] == '\n';
    return to;
  };
  for (size_t i = 0; i < xml.size();) {
    if (xml[i] != '<') {
      line += xml[i] == '\n';
      ++i;
      continue;
    }
    // comments, CDATA, declarations and processing instructions hold no
    // elements; an unterminated one is left for the parser to report
    const char* close = xml.compare(i, 4, "<!--") == 0 ? "-->" : xml.compare(i, 9, "<![CDATA[") == 0 ? "]]>" : nullptr;
    if (close != nullptr || (i + 1 < xml.size() && (xml[i + 1] == '!' || xml[i + 1] == '?'))) {
      const size_t end = close ? xml.find(close, i + 2) : xml.find('>', i);
      if (end == std::string::npos) return;
      i = skip_to(i, end) + (close ? 3 : 1);
      continue;
    }
    // a tag, to its '>' outside quoted attribute values
    const int tag_line = line;
    size_t k = i + 1;
    char quote = 0;
    for (; k < xml.size(); ++k) {
      const char c = xml[k];
      if (c == '\n') ++line;
      if (quote != 0) {
        if (c == quote) quote = 0;
      } else if (c == '"' || c == '\'') {
        quote = c;
      } else if (c == '>') {
        break;
      }
    }
    if (k >= xml.size()) return;  // unterminated: the parser reports it
    if (xml[i + 1] == '/') {
      // tinyxml2 ends the document silently at an end tag that closes nothing
      if (depth == 0)
        ThrowUserError(file, "line " + std::to_string(tag_line),
                       "an end tag that closes no element (" + mesh_text::Printable(std::string_view(xml).substr(i, k + 1 - i)) +
                           "); this is not " + a_what);
      --depth;
    } else if (depth + 1 > max_depth) {
      ThrowUserError(file, "line " + std::to_string(tag_line),
                     "elements nested more than " + std::to_string(max_depth) + " deep; this is not " + a_what);
    } else if (xml[k - 1] != '/') {
      ++depth;  // not <tag/>
    }
    i = k + 1;
  }
}

}  // namespace tb
