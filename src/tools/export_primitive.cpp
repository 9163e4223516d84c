// export_primitive: a primitive of config/primitives.yaml as the joint trajectory a robot driver takes
// (trajectory_msgs/JointTrajectory), printed as YAML in the layout of `rostopic echo`, which `rostopic pub -f`
// reads back. The trajectory starts from the simulator's rest posture (config/sim.yaml) and is computed by the
// simulator's own IK along its own Cartesian path (sim/trajectory.h).
#include "gesture_learning/common/cli.h"
#include "gesture_learning/ros/msg_conversion.h"
#include "gesture_learning/ros/settings_params.h"
#include "gesture_learning/sim/config.h"
#include "gesture_learning/sim/trajectory.h"
#include "gesture_learning/sim/world.h"

#include <yaml-cpp/yaml.h>

#include <iostream>
#include <string>

namespace {

const char* kUsage =
    "usage: export_primitive NAME [--primitives FILE] [--sim-config FILE] [--urdf FILE] [--sample-period S]\n"
    "                        [--no-velocities]\n"
    "Prints primitive NAME as a trajectory_msgs/JointTrajectory (YAML as rostopic echo prints it; rostopic pub -f\n"
    "reads it back): the arm joints named as on a NAO, from the rest posture of the simulator settings and back.\n"
    "  --primitives FILE    primitives (default: the package's config/primitives.yaml)\n"
    "  --sim-config FILE    simulator settings with rest_posture and ik_tolerance (default: config/sim.yaml)\n"
    "  --urdf FILE          robot description (default: urdf/nao.urdf)\n"
    "  --sample-period S    seconds between points on the path (default 0.05; every waypoint is a point too)\n"
    "  --no-velocities      positions only\n"
    "A base track (walking) is not a joint motion and is left out; a note on stderr says so.\n"
    "Exit status: 0, 1 for bad input (unknown primitive, unreadable file, unreachable waypoint), 2 for bad usage.\n";

void emitDuration(YAML::Emitter& y, const ros::Duration& d) {
  y << YAML::BeginMap << YAML::Key << "secs" << YAML::Value << d.sec << YAML::Key << "nsecs" << YAML::Value << d.nsec
    << YAML::EndMap;
}

std::string toYaml(const trajectory_msgs::JointTrajectory& m) {
  YAML::Emitter y;
  y.SetDoublePrecision(6);
  y << YAML::BeginMap;
  y << YAML::Key << "header" << YAML::Value << YAML::BeginMap << YAML::Key << "seq" << YAML::Value << m.header.seq
    << YAML::Key << "stamp" << YAML::Value << YAML::BeginMap << YAML::Key << "secs" << YAML::Value << m.header.stamp.sec
    << YAML::Key << "nsecs" << YAML::Value << m.header.stamp.nsec << YAML::EndMap << YAML::Key << "frame_id"
    << YAML::Value << YAML::SingleQuoted << m.header.frame_id << YAML::EndMap;
  y << YAML::Key << "joint_names" << YAML::Value << YAML::Flow << m.joint_names;
  y << YAML::Key << "points" << YAML::Value << YAML::BeginSeq;
  for (const auto& p : m.points) {
    y << YAML::BeginMap;
    y << YAML::Key << "positions" << YAML::Value << YAML::Flow << p.positions;
    y << YAML::Key << "velocities" << YAML::Value << YAML::Flow << p.velocities;
    y << YAML::Key << "accelerations" << YAML::Value << YAML::Flow << p.accelerations;
    y << YAML::Key << "effort" << YAML::Value << YAML::Flow << p.effort;
    y << YAML::Key << "time_from_start" << YAML::Value;
    emitDuration(y, p.time_from_start);
    y << YAML::EndMap;
  }
  y << YAML::EndSeq << YAML::EndMap;
  return std::string(y.c_str()) + "\n---\n";
}

}  // namespace

int main(int argc, char** argv) {
  using namespace gesture_learning;
  if (common::printHelp(argc, argv, kUsage)) return 0;
  std::string name, primitives_file, sim_file, urdf_file;
  sim::TrajectoryOptions options;
  bool period_given = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has_value = i + 1 < argc;
    if (a == "--primitives" && has_value) primitives_file = argv[++i];
    else if (a == "--sim-config" && has_value) sim_file = argv[++i];
    else if (a == "--urdf" && has_value) urdf_file = argv[++i];
    else if (a == "--sample-period" && has_value) {
      try {
        options.sample_period = std::stod(argv[++i]);
      } catch (const std::exception&) {
        options.sample_period = -1;
      }
      period_given = true;
    } else if (a == "--no-velocities") options.velocities = false;
    else if (!a.empty() && a[0] != '-' && name.empty()) name = a;
    else {
      std::cerr << "export_primitive: unexpected argument '" << a << "'\n" << kUsage;
      return 2;
    }
  }
  if (name.empty()) {
    std::cerr << "export_primitive: which primitive? (a name of config/primitives.yaml, e.g. hit)\n" << kUsage;
    return 2;
  }
  if (period_given && !(options.sample_period >= 0.001 && options.sample_period <= 10)) {
    std::cerr << "export_primitive: --sample-period must be a number of seconds in [0.001, 10]\n";
    return 2;
  }
  try {
    if (primitives_file.empty()) primitives_file = packagePath("config/primitives.yaml");
    if (sim_file.empty()) sim_file = packagePath("config/sim.yaml");
    if (urdf_file.empty()) urdf_file = packagePath("urdf/nao.urdf");
    const sim::SimConfig config = sim::loadSimConfig(sim_file);
    const sim::RobotModel model = sim::RobotModel::fromFile(urdf_file);
    const sim::PrimitiveLibrary library = sim::PrimitiveLibrary::fromFile(primitives_file);
    const sim::Primitive* primitive = library.find(name);
    if (!primitive) {
      std::string known;
      for (const auto& n : library.names()) known += (known.empty() ? "" : ", ") + n;
      std::cerr << "export_primitive: unknown primitive '" << name << "' in " << primitives_file << " (known: " << known
                << ")\n";
      return 1;
    }
    options.ik_tolerance = config.ik_tolerance;
    options.control_period = 1.0 / config.physics_rate;
    const std::vector<double> rest = sim::restPosture(config, model);
    const sim::JointTrajectory trajectory = sim::primitiveTrajectory(*primitive, model, rest, rest, options);
    if (sim::hasBaseMotion(*primitive))
      std::cerr << "export_primitive: note: '" << name << "' also moves the base (walks); that track is not a joint "
                << "motion and is not in the trajectory\n";
    std::cout << toYaml(toMsg(trajectory));
  } catch (const std::exception& e) {
    std::cerr << "export_primitive: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
