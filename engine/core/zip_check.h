// The structure check a .pt file (a state dict from torch.save or
// torch::pickle_save, a TorchScript module from torch.jit.save) passes before
// libtorch reads it. Both are zip archives: tensors stored, and (from Python's
// torch.jit.save) code entries deflated.
// libtorch's unpickler and zip reader are not hardened against damaged input,
// so a file cut short, with flipped bits or of another kind must never reach
// them: every central-directory entry must have its local header where it says,
// its data inside the file and a CRC-32 that matches the data; and it must be
// laid out as torch writes it: every entry under one folder that holds
// data.pkl and version (libtorch leaks what it has built when it refuses a zip
// of another kind, so such a file is refused here). A file crafted
// with correct checksums still reaches libtorch; what libtorch then does with
// it is libtorch's (docs/fuzzing.md).
#pragma once

#include <string>

namespace tb {

// Throws UserError "PATH: WHAT" naming the first entry that is wrong, with
// `kind` ("a state dict written by torch.save or teachbench", "a TorchScript
// module") in the message, when `bytes` is not a complete, undamaged zip
// archive of stored or deflated entries (deflated ones are inflated, with
// zlib, to check their CRC-32) in torch's layout.
void CheckTorchArchive(const std::string& path, const std::string& bytes, const std::string& kind);

}  // namespace tb
