// The on-disk format of a recording folder, shared by RecordingWriter and
// Recording: meta.json text, the header of each <stream>.bin file, and the
// JSON-lines records of markers.jsonl. Layout (version 1):
//
//   DIR/meta.json        {"format": "teachbench-recording", "version": 1, "program_version",
//                         "created", "complete", "scene", "seed", "rates_hz": {name: hz},
//                         "attributes": {name: text}, "streams": [{"name", "kind", "file",
//                         "columns", "units", "rate_hz": hz or "event", "rows" (when complete)}]}
//   DIR/<stream>.bin     32-byte header, then rows of `columns` little-endian float64
//                        header: "TBSTREAM", u32 version = 1, u32 header bytes = 32,
//                                u32 columns, u32 0x01020304 (byte order), u64 0
//   DIR/markers.jsonl    one {"t": seconds, "text": "..."} object per line, '\n'-terminated
//
// meta.json is replaced atomically; "complete": true is written only by close().
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "engine/recording/recording_types.h"

namespace tb {

// Everything meta.json holds.
struct RecordingMeta {
  RecordingInfo info;
  std::vector<StreamInfo> streams;  // in declaration order, markers included
  bool complete = false;
};

inline constexpr size_t kStreamHeaderBytes = 32;
inline constexpr uint32_t kStreamFileVersion = 1;
// Marker texts longer than this are cut (at a UTF-8 character boundary).
inline constexpr size_t kMaxMarkerTextBytes = 4096;
// Upper bound of one encoded marker line for a text of kMaxMarkerTextBytes.
inline constexpr size_t kMaxMarkerLineBytes = 6 * kMaxMarkerTextBytes + 64;

// Serialises meta.json (pretty-printed, with a trailing newline). With
// `with_rows` each stream carries its "rows" count (written at close).
std::string MetaToJsonText(const RecordingMeta& meta, bool with_rows);

// Parses meta.json text. `file` names the file in error messages. Throws
// UserError "FILE: key 'streams[2].columns': expected array, got string" and
// the like, and a clear message for another format or a newer version.
RecordingMeta ParseMetaText(const std::string& text, const std::string& file);

// Writes the 32-byte header of a .bin stream file.
void EncodeStreamHeader(uint32_t columns, unsigned char out[kStreamHeaderBytes]);

// Checks a .bin header; throws UserError naming `file` for a bad magic, a
// newer version, another byte order or a column count that is not `columns`.
void CheckStreamHeader(const unsigned char* data, size_t size, uint32_t columns,
                       const std::string& file);

// Encodes one marker line into `out` (capacity `cap` >= kMaxMarkerLineBytes)
// without allocating; returns the bytes written. Text beyond
// kMaxMarkerTextBytes is cut. Non-finite times are written as null.
size_t EncodeMarkerLine(double t, std::string_view text, char* out, size_t cap);

// True for a valid stream name: 1-64 characters of [A-Za-z0-9_.-], not
// starting with '.'. "markers" is reserved for the marker stream.
bool IsValidStreamName(const std::string& name);

}  // namespace tb
