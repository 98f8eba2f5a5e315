// TinyXML parses nested elements recursively, so a file nested thousands deep
// overflows the stack: each XML loader (URDF, Collada) measures the nesting
// first.
#pragma once

#include <string>

namespace tb {

// Throws UserError "FILE: line N: elements nested more than MAX deep; this is
// not A_WHAT" when an element of `xml` sits deeper than `max_depth`.
// Comments, CDATA and declarations do not count; an unterminated one is left
// for the parser to report.
void CheckXmlDepth(const std::string& file, const std::string& xml, int max_depth, const std::string& a_what);

}  // namespace tb
