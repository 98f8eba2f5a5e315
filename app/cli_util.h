// Small helpers shared by the command files.
#pragma once

#include <string>

#include "engine/physics/stepper.h"
#include "engine/scene/scene.h"

namespace tb {

// Throws UserError naming --width/--height when outside 16..8192 px.
void CheckSize(int width, int height);
// CheckedScenePath (a scene name or path; UserError when the file is missing)
// is engine/scene/scene.h's.
// Creates the folder that will hold `out`.
void EnsureParent(const std::string& out);
// `--stepper auto|joint_space|ode`; throws UserError naming the option.
Stepper ParseStepperOption(const std::string& text);
// Says a stepper note (Simulation::stepperNote) once on stderr; "" says nothing.
void SayStepperNote(const std::string& note);
// Warns on stderr when contact solves ended above the tolerance.
void WarnUnconverged(unsigned long long unconverged, unsigned long long solves, double worst_residual);

}  // namespace tb
