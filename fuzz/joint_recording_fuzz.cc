// AMI joint recording CSV (engine/workflows/ami/joint_recording.h): the CSV
// reader, then the recording checks and resampling.
#include <string_view>

#include "engine/core/csv.h"
#include "engine/workflows/ami/joint_recording.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  tb::fuzz::ExpectUserErrorOnly([&] {
    tb::CsvTable t = tb::ParseCsv(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.csv");
    tb::JointRecordingFromCsv(t, "fuzz.csv");
  });
  return 0;
}
