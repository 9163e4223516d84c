// The package's own simulator files for the sim gtests, read once from the source tree the test was built from
// (GL_SOURCE_DIR, set by cmake/sim_tests.cmake), and a link's position by the model's forward kinematics.
#pragma once

#include "gesture_learning/sim/config.h"
#include "gesture_learning/sim/world.h"

#include <string>
#include <vector>

namespace gesture_learning::sim::test_files {

inline std::string packagePath(const std::string& relative) { return std::string(GL_SOURCE_DIR) + "/" + relative; }

inline const RobotModel& model() {
  static const RobotModel m = RobotModel::fromFile(packagePath("urdf/nao.urdf"));
  return m;
}
inline const PrimitiveLibrary& library() {
  static const PrimitiveLibrary l = PrimitiveLibrary::fromFile(packagePath("config/primitives.yaml"));
  return l;
}
inline const SimConfig& shippedConfig() {
  static const SimConfig c = loadSimConfig(packagePath("config/sim.yaml"));
  return c;
}

// `link`'s origin in `frame`, by RobotModel's own forward kinematics (not the IK's chain solver).
inline Eigen::Vector3d linkIn(const std::vector<double>& q, const std::string& link, const std::string& frame) {
  const RobotModel& m = model();
  return (m.linkPose(q, m.linkIndex(frame)).inverse() * m.linkPose(q, m.linkIndex(link))).translation();
}

}  // namespace gesture_learning::sim::test_files
