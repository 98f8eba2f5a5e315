// Recording folders (engine/recording/recording.h, export.h) as `teachbench
// export` reads them: the input (fuzz/recording_input.h) is unpacked into a
// folder — meta.json and the stream files (.bin streams, markers.jsonl) — which
// Recording::Open reads; then every stream is aligned as the HDF5 exporter
// does, and the mode byte may export it to CSV, HDF5 or JSON.
#include <filesystem>
#include <string>

#include "engine/core/error.h"
#include "engine/recording/export.h"
#include "engine/recording/recording.h"
#include "engine/recording/recording_format.h"
#include "fuzz/fuzz_util.h"
#include "fuzz/recording_input.h"

namespace fs = std::filesystem;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  static const std::string& root = tb::fuzz::ScratchFolder("recording");
  const std::string dir = root + "/rec";
  std::error_code ec;
  fs::remove_all(dir, ec);
  fs::create_directories(dir);
  const std::vector<std::string_view> parts =
      tb::fuzz::SplitRecording(std::string_view(reinterpret_cast<const char*>(data) + 1, size - 1));
  tb::fuzz::WriteBytes(dir + "/meta.json", parts[0].data(), parts[0].size());
  // the stream files go where meta.json says (a meta.json the reader refuses
  // is a UserError of Open below, so its streams need no files)
  try {
    const tb::RecordingMeta meta = tb::ParseMetaText(std::string(parts[0]), dir + "/meta.json");
    for (size_t i = 0; i < meta.streams.size() && i + 1 < parts.size(); ++i)
      tb::fuzz::WriteBytes(dir + "/" + meta.streams[i].file, parts[i + 1].data(), parts[i + 1].size());
  } catch (const tb::UserError&) {
  }
  const int mode = data[0] & 3;
  tb::ExportOptions options;
  options.allow_partial = (data[0] & 4) != 0;
  options.overwrite = true;
  tb::fuzz::ExpectUserErrorOnly([&] {
    const tb::Recording rec = tb::Recording::Open(dir);
    const int64_t samples = tb::AlignedSampleCount(rec);
    for (int i = 0; i < rec.streamCount(); ++i) tb::AlignStream(rec, i, samples);
    static const tb::ExportFormat kFormats[] = {tb::ExportFormat::kCsv, tb::ExportFormat::kHdf5,
                                                tb::ExportFormat::kJson};
    if (mode > 0) {
      const tb::ExportFormat format = kFormats[mode - 1];
      tb::ExportRecordings({&rec}, format, root + "/out." + tb::ExportFormatName(format), options);
    }
  });
  return 0;
}
