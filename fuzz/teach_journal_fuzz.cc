// TeachMe teaching journal (engine/workflows/teachme/journal.h). The first
// byte picks the mode: odd, the bytes are the file as they are; even, each
// line of the rest is a record's JSON and gets the header and its right
// CRC-32 here, so the records reach the record parser (a fuzzer seldom guesses
// a checksum).
#include <cstdio>
#include <string>

#include "engine/workflows/teachme/journal.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const std::string rest = tb::fuzz::Text(data + 1, size - 1);
  std::string text;
  if (data[0] & 1) {
    text = rest;
  } else {
    text = "# teachbench teaching journal, version " + std::to_string(tb::kTeachJournalVersion) + "\n";
    size_t pos = 0;
    while (pos < rest.size()) {
      const size_t nl = rest.find('\n', pos);
      const std::string body = rest.substr(pos, nl == std::string::npos ? std::string::npos : nl - pos);
      char crc[16];
      std::snprintf(crc, sizeof crc, "%08x ", unsigned(tb::Crc32(body)));
      text += crc + body + (nl == std::string::npos ? "" : "\n");
      pos = nl == std::string::npos ? rest.size() : nl + 1;
    }
  }
  tb::fuzz::ExpectUserErrorOnly([&] { tb::ParseTeachJournal(text, "journal.tbj"); });
  return 0;
}
