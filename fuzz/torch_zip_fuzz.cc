// The zip check a .pt file passes before libtorch reads it
// (engine/core/zip_check.h): a state dict or TorchScript module that is cut
// short, damaged or of another kind must be refused here, with a UserError.
// (libtorch itself is not in the fuzz build; what reaches it is an archive
// whose every entry matches its CRC-32.)
#include "engine/core/zip_check.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  tb::fuzz::ExpectUserErrorOnly(
      [&] { tb::CheckTorchArchive("fuzz.pt", tb::fuzz::Text(data, size), "a state dict"); });
  return 0;
}
