#include "ui/panels.h"

namespace tb {

std::unique_ptr<Panel> MakeDmpPanel(Workbench&) { return nullptr; }  // replaced by the DMP panel

}  // namespace tb
