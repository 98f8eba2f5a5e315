#include "engine/learning/backend.h"

namespace tb {

const char* NoTorchMessage() {
  return "tb_learning: built without libtorch (TB_WITH_TORCH=OFF); install libtorch-dev "
         "(scripts/setup.sh) and configure with -DTB_WITH_TORCH=ON";
}

}  // namespace tb
