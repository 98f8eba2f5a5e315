// Builders of small NTU `.skeleton` texts for the skeleton tests, line by
// line as a person would write them, so each test states exactly what the
// file holds.
#pragma once

#include <array>
#include <cstdio>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace tb::test {

// One joint line: x y z, then depth, colour and orientation values that are
// easy to recognise, then the tracking state.
inline std::string JointLine(const Eigen::Vector3d& p, int state = 2) {
  char buf[200];
  std::snprintf(buf, sizeof buf, "%.7g %.7g %.7g 250.5 200.25 950.5 540.25 0.5 -0.5 0.25 -0.25 %d", p.x(), p.y(),
                p.z(), state);
  return buf;
}

// A body: the info line, "25", 25 joint lines. `states` default all 2.
inline std::vector<std::string> BodyLines(const std::string& body_id, const std::array<Eigen::Vector3d, 25>& joints,
                                          const std::array<int, 25>* states = nullptr) {
  std::vector<std::string> lines;
  lines.push_back(body_id + " 0 1 1 1 1 0 0.02764709 0.05745083 2");
  lines.push_back("25");
  for (int j = 0; j < 25; ++j) lines.push_back(JointLine(joints[size_t(j)], states ? (*states)[size_t(j)] : 2));
  return lines;
}

// Joints of a standing person facing a Kinect 3 m away (camera space: x to
// the sensor's left, y up, z away from it): the person's left is -x.
// `forearm_m` is the left forearm's length (elbow -> wrist, straight down).
inline std::array<Eigen::Vector3d, 25> StandingPerson(double x_offset = 0.0, double forearm_m = 0.25) {
  std::array<Eigen::Vector3d, 25> j;
  auto set = [&](int ntu, double x, double y, double z) { j[size_t(ntu - 1)] = Eigen::Vector3d(x + x_offset, y, z); };
  set(1, 0.0, -0.30, 3.0);   // spine base
  set(2, 0.0, 0.0, 3.0);     // spine mid
  set(3, 0.0, 0.30, 3.0);    // neck
  set(4, 0.0, 0.45, 3.0);    // head
  set(5, -0.17, 0.18, 3.0);  // left shoulder
  set(6, -0.20, -0.10, 3.0);  // left elbow (0.2816 m below-out)
  set(7, -0.20, -0.10 - forearm_m, 3.0);  // left wrist
  set(8, -0.20, -0.10 - forearm_m - 0.08, 3.0);
  set(9, 0.17, 0.18, 3.0);  // right shoulder
  set(10, 0.20, -0.10, 3.0);
  set(11, 0.20, -0.35, 3.0);
  set(12, 0.20, -0.43, 3.0);
  set(13, -0.08, -0.35, 3.0);  // left hip
  set(14, -0.08, -0.75, 3.0);
  set(15, -0.08, -1.15, 3.0);
  set(16, -0.08, -1.20, 2.9);
  set(17, 0.08, -0.35, 3.0);  // right hip
  set(18, 0.08, -0.75, 3.0);
  set(19, 0.08, -1.15, 3.0);
  set(20, 0.08, -1.20, 2.9);
  set(21, 0.0, 0.22, 3.0);  // spine shoulder
  set(22, -0.20, -0.10 - forearm_m - 0.14, 3.0);
  set(23, -0.17, -0.10 - forearm_m - 0.06, 2.97);
  set(24, 0.20, -0.57, 3.0);
  set(25, 0.17, -0.41, 2.97);
  return j;
}

// Joins lines with `eol` ("\n" or "\r\n"), ending with one.
inline std::string Join(const std::vector<std::string>& lines, const std::string& eol = "\n") {
  std::string out;
  for (const std::string& l : lines) out += l + eol;
  return out;
}

inline void Append(std::vector<std::string>& to, const std::vector<std::string>& more) {
  to.insert(to.end(), more.begin(), more.end());
}

}  // namespace tb::test
