#include "gesture_learning/sim/robot_model.h"

#include <kdl_parser/kdl_parser.hpp>
#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <sstream>
#include <stdexcept>

namespace gesture_learning::sim {

Eigen::Isometry3d toEigen(const KDL::Frame& f) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) t.linear()(r, c) = f.M(r, c);
    t.translation()(r) = f.p(r);
  }
  return t;
}

namespace {

Eigen::Isometry3d toEigen(const urdf::Pose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).toRotationMatrix();
  t.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return t;
}

BodyPart partOf(const std::string& link) {
  if (link == "Head" || link == "Neck") return BodyPart::Head;
  if (link == "torso") return BodyPart::Torso;
  if (link.rfind("L", 0) == 0 || link.rfind("l_", 0) == 0) return link == "l_leg" ? BodyPart::Legs : BodyPart::LeftArm;
  if (link.rfind("R", 0) == 0 || link.rfind("r_", 0) == 0) return link == "r_leg" ? BodyPart::Legs : BodyPart::RightArm;
  return BodyPart::Other;
}

}  // namespace

RobotModel RobotModel::fromFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("robot description " + path + ": cannot open file");
  std::stringstream ss;
  ss << in.rdbuf();
  return fromString(ss.str(), path);
}

RobotModel RobotModel::fromString(const std::string& xml, const std::string& source) {
  urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDF(xml);
  if (!urdf) throw std::runtime_error("robot description " + source + ": not a valid URDF (urdfdom could not parse it)");
  RobotModel m;
  m.xml_ = xml;
  KDL::Tree robot;
  if (!kdl_parser::treeFromUrdfModel(*urdf, robot))
    throw std::runtime_error("robot description " + source + ": kdl_parser could not build a kinematic tree");
  for (const char* name : {PlanarBase::kOdom, "base_x_link", "base_y_link", "base_x", "base_y", "base_yaw"})
    if (urdf->getLink(name) || urdf->getJoint(name))
      throw std::runtime_error("robot description " + source + ": '" + name +
                               "' belongs to the simulator's planar base (robot_model.h), not to the robot");
  // The planar base, then the robot below base_footprint (KDL's addTree hangs the root's children on the hook).
  const std::map<std::string, JointLimits> base_limits{
      {"base_x", {"base_x", -3.0, 3.0, 0.6, true, true}},
      {"base_y", {"base_y", -3.0, 3.0, 0.6, true, true}},
      {"base_yaw", {"base_yaw", -M_PI, M_PI, 2.0, false, true}}};
  m.tree_ = KDL::Tree(PlanarBase::kOdom);
  m.tree_.addSegment(KDL::Segment("base_x_link", KDL::Joint("base_x", KDL::Joint::TransX)), PlanarBase::kOdom);
  m.tree_.addSegment(KDL::Segment("base_y_link", KDL::Joint("base_y", KDL::Joint::TransY)), "base_x_link");
  m.tree_.addSegment(KDL::Segment(PlanarBase::kFootprint, KDL::Joint("base_yaw", KDL::Joint::RotZ)), "base_y_link");
  const std::string root = urdf->getRoot()->name;
  if (root != PlanarBase::kFootprint)
    m.tree_.addSegment(KDL::Segment(root, KDL::Joint(root + "_on_footprint", KDL::Joint::None)), PlanarBase::kFootprint);
  if (!m.tree_.addTree(robot, root))
    throw std::runtime_error("robot description " + source + ": cannot attach its root '" + root + "' to the planar base");

  // Walk the KDL tree root-first so parents come before children (forward kinematics in one pass).
  std::function<void(const KDL::SegmentMap::const_iterator&, int)> walk = [&](const KDL::SegmentMap::const_iterator& it,
                                                                               int parent) {
    LinkInfo info;
    info.name = it->first;
    info.parent = parent;
    info.segment = it->second.segment;
    const KDL::Joint& j = info.segment.getJoint();
    const auto base = base_limits.find(j.getName());
    info.planar_base = info.name == PlanarBase::kOdom || base != base_limits.end();
    if (base != base_limits.end()) {
      info.joint = static_cast<int>(m.joints_.size());
      m.joint_index_[base->first] = info.joint;
      m.joints_.push_back(base->second);
    } else if (parent >= 0 && j.getType() != KDL::Joint::None) {
      urdf::JointConstSharedPtr uj = urdf->getJoint(j.getName());
      if (!uj || !uj->limits)
        throw std::runtime_error("robot description " + source + ": joint '" + j.getName() + "' has no <limit>");
      JointLimits lim;
      lim.name = j.getName();
      lim.lower = uj->limits->lower;
      lim.upper = uj->limits->upper;
      lim.velocity = uj->limits->velocity;
      lim.prismatic = uj->type == urdf::Joint::PRISMATIC;
      if (!(lim.lower <= lim.upper) || lim.velocity <= 0)
        throw std::runtime_error("robot description " + source + ": joint '" + lim.name +
                                 "' has an empty range or a non-positive velocity limit");
      info.joint = static_cast<int>(m.joints_.size());
      m.joint_index_[lim.name] = info.joint;
      m.joints_.push_back(lim);
    }
    const int self = static_cast<int>(m.links_.size());
    m.link_index_[info.name] = self;
    m.links_.push_back(info);
    for (const auto& child : GetTreeElementChildren(it->second)) walk(child, self);
  };
  walk(m.tree_.getRootSegment(), -1);

  for (std::size_t li = 0; li < m.links_.size(); ++li) {
    urdf::LinkConstSharedPtr link = urdf->getLink(m.links_[li].name);
    if (!link) continue;  // KDL's artificial root
    for (const auto& v : link->visual_array) {
      if (!v || !v->geometry) continue;
      VisualShape s;
      s.link = static_cast<int>(li);
      s.name = v->name;
      s.origin = toEigen(v->origin);
      s.part = partOf(link->name);
      switch (v->geometry->type) {
        case urdf::Geometry::BOX: {
          auto b = std::static_pointer_cast<urdf::Box>(v->geometry);
          s.kind = ShapeKind::Box;
          s.size = Eigen::Vector3d(b->dim.x, b->dim.y, b->dim.z);
          break;
        }
        case urdf::Geometry::SPHERE: {
          s.kind = ShapeKind::Sphere;
          s.size = Eigen::Vector3d(std::static_pointer_cast<urdf::Sphere>(v->geometry)->radius, 0, 0);
          break;
        }
        case urdf::Geometry::CYLINDER: {
          auto c = std::static_pointer_cast<urdf::Cylinder>(v->geometry);
          s.kind = ShapeKind::Cylinder;
          s.size = Eigen::Vector3d(c->radius, c->length, 0);
          break;
        }
        default:
          throw std::runtime_error("robot description " + source + ": link '" + link->name +
                                   "' has a mesh visual; the simulator renders boxes, spheres and cylinders only");
      }
      if (v->material) s.colour = Eigen::Vector3f(v->material->color.r, v->material->color.g, v->material->color.b);
      s.led = v->name.rfind("led", 0) == 0;
      m.visuals_.push_back(s);
    }
  }
  if (m.joints_.size() <= base_limits.size())
    throw std::runtime_error("robot description " + source + ": no movable joints");
  return m;
}

int RobotModel::linkIndex(const std::string& name) const {
  auto it = link_index_.find(name);
  return it == link_index_.end() ? -1 : it->second;
}

int RobotModel::jointIndex(const std::string& name) const {
  auto it = joint_index_.find(name);
  return it == joint_index_.end() ? -1 : it->second;
}

void RobotModel::linkPoses(const std::vector<double>& q, std::vector<Eigen::Isometry3d>& poses) const {
  poses.resize(links_.size());
  for (std::size_t i = 0; i < links_.size(); ++i) {
    const LinkInfo& l = links_[i];
    const double qi = l.joint >= 0 ? q.at(static_cast<std::size_t>(l.joint)) : 0.0;
    const Eigen::Isometry3d local = toEigen(l.segment.pose(qi));
    poses[i] = l.parent >= 0 ? poses[static_cast<std::size_t>(l.parent)] * local : local;
  }
}

Eigen::Isometry3d RobotModel::linkPose(const std::vector<double>& q, int link) const {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (int i = link; i >= 0; i = links_[static_cast<std::size_t>(i)].parent) {
    const LinkInfo& l = links_[static_cast<std::size_t>(i)];
    const double qi = l.joint >= 0 ? q.at(static_cast<std::size_t>(l.joint)) : 0.0;
    t = toEigen(l.segment.pose(qi)) * t;
  }
  return t;
}

void RobotModel::clampToLimits(std::vector<double>& q) const {
  for (std::size_t i = 0; i < joints_.size() && i < q.size(); ++i)
    q[i] = std::min(joints_[i].upper, std::max(joints_[i].lower, q[i]));
}

}  // namespace gesture_learning::sim
