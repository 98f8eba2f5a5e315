// Small helpers shared by the command files.
#pragma once

#include <string>

#include "engine/physics/stepper.h"

namespace tb {

// Throws UserError naming --width/--height when outside 16..8192 px.
void CheckSize(int width, int height);
// Resolves a scene name or path; throws UserError when the file is missing.
std::string CheckedScenePath(const std::string& scene);
// Creates the folder that will hold `out`.
void EnsureParent(const std::string& out);
// `--stepper auto|joint_space|ode`; throws UserError naming the option.
Stepper ParseStepperOption(const std::string& text);
// Says a stepper note (Simulation::stepperNote) once on stderr; "" says nothing.
void SayStepperNote(const std::string& note);
// Warns on stderr when contact solves ended above the tolerance.
void WarnUnconverged(unsigned long long unconverged, unsigned long long solves, double worst_residual);

}  // namespace tb
