// The user's choice of who steps a world's dynamics (WorldOptions::stepper,
// `--stepper`, "stepper" in scenes, scripts and sessions). Its own small
// header so that scene and workflow descriptions name it without World.
#pragma once

#include <string>

namespace tb {

// Who steps the dynamics (`--stepper auto|joint_space|ode`): kJointSpace,
// the fixed-base robots in joint coordinates (JointSpaceDynamics; ODE still
// collides and steps nothing), possible only when every dynamic body is a
// link of a fixed-base robot; kOde, ODE's maximal coordinates for the whole
// world; kAuto, joint space when the scene allows it, else ODE.
enum class Stepper { kAuto, kJointSpace, kOde };
const char* StepperName(Stepper s);  // "auto", "joint_space", "ode"
// Parses a StepperName; throws std::invalid_argument naming the choices.
Stepper ParseStepper(const std::string& name);

}  // namespace tb
