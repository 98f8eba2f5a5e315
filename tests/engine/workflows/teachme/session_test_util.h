// Fixtures of the teaching-session tests (session_test.cc and the child
// process session_child.cc): a clean generated clip of 160 frames and the
// teacher's stand-in pose for a frame, known to both processes.
#pragma once

#include <cmath>
#include <string>

#include <Eigen/Core>

#include "engine/skeleton/generator.h"
#include "engine/skeleton/nao_arm.h"
#include "engine/skeleton/ntu_skeleton.h"

namespace tb {

// Writes a generated waving clip with no glitches, empty frames or passers-by
// (every frame kept) to `path`; returns its frame count.
inline int WriteSessionTestClip(const RobotModel& nao, const std::string& path, int frames = 160) {
  SkeletonGeneratorOptions g;
  g.frames = frames;
  g.subject = 3;
  g.passer_by_probability = 0;
  g.glitch_rate = 0;
  g.empty_start_probability = 0;
  WriteNtuSkeleton(path, GenerateSkeletonClip(nao, g).clip);
  return frames;
}

// The pose "the teacher" gives frame `frame` (inside the NAO limits), version
// `v` for re-teaching: a smooth function both processes compute bit for bit.
inline Eigen::VectorXd SessionTestPose(int frame, int v = 0) {
  Eigen::VectorXd q(kNaoArmJointCount);
  for (int j = 0; j < kNaoArmJointCount; ++j) q[j] = 0.3 * std::sin(0.1 * frame + 0.7 * j + 0.5 * v);
  q[kLElbowRoll] -= 0.8;  // the elbow rolls' limits exclude 0 (L -1.54..-0.03, R 0.03..1.54 rad)
  q[kRElbowRoll] += 0.8;
  return q;
}

}  // namespace tb
