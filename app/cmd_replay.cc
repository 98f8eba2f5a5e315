// `teachbench replay SCRIPT... --out DIR`: headless scripted replays (issue 4).
#include "app/command.h"

namespace tb {

void RegisterReplayCommand(CLI::App& app, CommandRegistry& reg) {
  (void)app;
  (void)reg;
}

}  // namespace tb
