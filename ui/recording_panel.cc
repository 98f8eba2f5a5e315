#include "ui/panels.h"

namespace tb {

std::unique_ptr<Panel> MakeRecordingPanel(Workbench&) { return nullptr; }  // replaced by the recording panel

}  // namespace tb
