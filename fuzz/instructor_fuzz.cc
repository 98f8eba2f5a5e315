// AMI instructor rule JSON (engine/workflows/ami/instructor.h), then a few
// assessments as the instructor mode runs them.
#include "engine/workflows/ami/instructor.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  tb::fuzz::ExpectUserErrorOnly([&] {
    const tb::InstructorRule rule = tb::InstructorRuleFromJson(tb::fuzz::Text(data, size), "fuzz.json");
    tb::InstructorMode mode(rule, tb::Factors{0.8, 0.06}, tb::Factors{}, tb::SafeRange{});
    for (double c : {0.0, 0.01, 0.5, 0.1, 0.0, 0.0}) mode.assess(c);
  });
  return 0;
}
