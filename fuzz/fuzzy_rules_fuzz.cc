// Fuzzy rules JSON (engine/workflows/ami/fuzzy.h), then one inference as the
// AMI instructor runs it.
#include <vector>

#include "engine/workflows/ami/fuzzy.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  tb::fuzz::ExpectUserErrorOnly([&] {
    tb::FuzzyEngine e = tb::FuzzyEngine::FromJson(tb::fuzz::Text(data, size), "fuzz.json");
    e.infer(std::vector<double>(e.inputs().size(), 0.5));
  });
  return 0;
}
