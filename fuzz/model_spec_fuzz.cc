// Network architecture STEM.json (engine/learning/model_files.h): every kind's
// parser on each input (the weights STEM.pt need libtorch).
#include <string>

#include "engine/learning/model_files.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text = tb::fuzz::Text(data, size);
  tb::fuzz::ExpectUserErrorOnly([&] { tb::MlpSpecFromJson(text, "mlp.json"); });
  tb::fuzz::ExpectUserErrorOnly([&] { tb::GaussianPolicySpecFromJson(text, "policy.json"); });
  tb::fuzz::ExpectUserErrorOnly([&] { tb::VaeSpecFromJson(text, "vae.json"); });
  tb::fuzz::ExpectUserErrorOnly([&] { tb::DdpgSpecFromJson(text, "ddpg.json"); });
  tb::fuzz::ExpectUserErrorOnly([&] { tb::GruSpecFromJson(text, "gru.json"); });
  return 0;
}
