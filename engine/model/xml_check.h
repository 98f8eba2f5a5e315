// What each XML loader (URDF on TinyXML 2.6, Collada on tinyxml2) checks
// before the parser sees a text: TinyXML 2.6 reads past its buffer on a UTF-8
// sequence cut short, and parses nested elements recursively, so a file nested
// thousands deep overflows the stack (tinyxml2 refuses 99 levels and more with
// its own message; the Collada reader checks below that, for ours).
#pragma once

#include <string>

namespace tb {

// Throws UserError "FILE: line N: not UTF-8 text (byte 0xNN); save the file as
// UTF-8" at the first byte that does not start a whole UTF-8 sequence.
void CheckXmlUtf8(const std::string& file, const std::string& xml);

// Throws UserError "FILE: line N: elements nested more than MAX deep; this is
// not A_WHAT" when an element of `xml` sits deeper than `max_depth`, and
// "FILE: line N: an end tag that closes no element (</x>); this is not
// A_WHAT" for an end tag outside every element (tinyxml2 ends the document
// there without an error, dropping the rest). Comments, CDATA and
// declarations do not count; quoted attribute values are skipped; an
// unterminated construct is left for the parser to report.
void CheckXmlDepth(const std::string& file, const std::string& xml, int max_depth, const std::string& a_what);

}  // namespace tb
