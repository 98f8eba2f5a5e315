// Whether engine/learning runs on libtorch. The CMake option TB_WITH_TORCH (ON by
// default) links libtorch into tb_learning; with it OFF the library is a stub whose
// network constructors and model-file functions throw UserError(NoTorchMessage()).
//
// Threads: every torch computation in this library runs on one intra-op thread and
// one inter-op thread (set on the first call in each thread), which is what makes the
// same seed and data give bit-identical weights.
#pragma once

namespace tb {

// True when built with TB_WITH_TORCH=ON.
bool TorchAvailable();

// Puts torch on one intra-op and one inter-op thread for the calling thread. Every
// entry point of this library calls it; call it yourself before using torch
// elsewhere in the same thread. No-op without libtorch.
void UseOneTorchThread();

// "tb_learning: built without libtorch (TB_WITH_TORCH=OFF); ..." (one line).
const char* NoTorchMessage();

}  // namespace tb
