// Whether engine/learning runs on libtorch. The CMake option TB_WITH_TORCH (ON by
// default) builds the networks on libtorch, in a module (libtb_learning_torch.so)
// that tb_learning loads on the first use of a network, so programs that use none do
// not load libtorch at all; when the module cannot be loaded, that first use throws
// UserError. With TB_WITH_TORCH=OFF the network constructors and model-file functions
// throw UserError(NoTorchMessage()).
//
// Threads: every torch computation in this library runs on one intra-op thread and
// one inter-op thread (set on the first call in each thread), which is what makes the
// same seed and data give bit-identical weights.
#pragma once

namespace tb {

// True when built with TB_WITH_TORCH=ON (says nothing of whether the module loads).
bool TorchAvailable();

// Puts torch on one intra-op and one inter-op thread for the calling thread. Every
// entry point of this library calls it; call it yourself before using torch
// elsewhere in the same thread (it loads the module). No-op without libtorch.
void UseOneTorchThread();

// "tb_learning: built without libtorch (TB_WITH_TORCH=OFF); ..." (one line).
const char* NoTorchMessage();

}  // namespace tb
