// RobotModel: the NAO description (urdf/nao.urdf) as the simulator needs it — movable joints with limits, the
// link tree for forward kinematics, and every visual shape with its colour. urdfdom parses the file and
// kdl_parser turns it into a KDL tree, so the numbers the simulator moves by are exactly the URDF's.
#pragma once

#include <Eigen/Geometry>
#include <kdl/tree.hpp>

#include <map>
#include <string>
#include <vector>

namespace gesture_learning::sim {

enum class ShapeKind { Box, Sphere, Cylinder };

// Which part of the robot a visual belongs to: the perception side needs head and torso boxes.
enum class BodyPart : std::uint8_t { Other = 0, Head = 1, Torso = 2, LeftArm = 3, RightArm = 4, Legs = 5 };

struct VisualShape {
  int link = -1;                 // index into RobotModel::links()
  std::string name;              // URDF visual name ("led_eye_l", ...), may be empty
  ShapeKind kind = ShapeKind::Box;
  Eigen::Vector3d size{0, 0, 0}; // box: full extents; sphere: (r, 0, 0); cylinder: (r, length, 0), axis = local z
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  // in the link frame
  Eigen::Vector3f colour{1, 1, 1};                           // linear RGB 0..1
  bool led = false;              // lit by the robot's LED state (eyes, chest button)
  BodyPart part = BodyPart::Other;
};

struct JointLimits {
  std::string name;
  double lower = 0, upper = 0;   // rad or m
  double velocity = 0;           // rad/s or m/s
  bool prismatic = false;
  bool planar_base = false;      // base_x, base_y, base_yaw: the simulator's drive, not a joint of the robot
};

struct LinkInfo {
  std::string name;
  int parent = -1;               // index of the parent link, -1 for the root
  int joint = -1;                // index into joints() of the joint from the parent, -1 if fixed
  KDL::Segment segment;          // joint + tip frame relative to the parent link
  bool planar_base = false;      // odom, base_x_link, base_y_link, base_footprint: above the URDF's links
};

// The planar base the simulator moves a robot by (the thesis' "approach", "evade"; the feet slide instead of
// walking): three joints above the description's root, odom -> base_x_link (base_x, along x) -> base_y_link
// (base_y, along y) -> base_footprint (base_yaw, about z). They are not in the URDF, which describes the robot as
// a real NAO's does (its root on the floor, base_footprint): a real robot's odometry is the tf odom ->
// base_footprint, and so is the simulator's (the three joints composed), so no robot_description reader sees
// joints a NAO does not have. Limits: +-3 m at 0.6 m/s, +-pi at 2 rad/s.
struct PlanarBase {
  static constexpr const char* kOdom = "odom";
  static constexpr const char* kFootprint = "base_footprint";
};

class RobotModel {
 public:
  // Throws std::runtime_error naming the file and what is wrong with it. The URDF's root hangs below the planar
  // base (PlanarBase): it is base_footprint itself when the URDF's root has that name, else a child of it.
  static RobotModel fromFile(const std::string& path);
  static RobotModel fromString(const std::string& xml, const std::string& source_name = "<string>");

  const std::vector<LinkInfo>& links() const { return links_; }
  const std::vector<JointLimits>& joints() const { return joints_; }
  const std::vector<VisualShape>& visuals() const { return visuals_; }
  const KDL::Tree& tree() const { return tree_; }
  const std::string& xml() const { return xml_; }

  int linkIndex(const std::string& name) const;    // -1 if absent
  int jointIndex(const std::string& name) const;   // -1 if absent

  // Index of the link base_footprint (the planar base's last link).
  int footprintLink() const { return linkIndex(PlanarBase::kFootprint); }

  // Pose of every link in the root (odom) frame for joint positions q (size joints().size()).
  void linkPoses(const std::vector<double>& q, std::vector<Eigen::Isometry3d>& poses) const;
  Eigen::Isometry3d linkPose(const std::vector<double>& q, int link) const;

  // q clamped into the limits, joint by joint.
  void clampToLimits(std::vector<double>& q) const;

 private:
  std::vector<LinkInfo> links_;        // parents always before children
  std::vector<JointLimits> joints_;
  std::vector<VisualShape> visuals_;
  std::map<std::string, int> link_index_, joint_index_;
  KDL::Tree tree_;
  std::string xml_;
};

Eigen::Isometry3d toEigen(const KDL::Frame& f);

}  // namespace gesture_learning::sim
