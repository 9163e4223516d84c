// sim_workspace: how far each arm waypoint of a primitive lies inside the NAO arm's reachable workspace, starting
// from the rest posture of config/sim.yaml. The workspace is sampled (random postures of the four IK joints within
// their limits, 1 cm voxels); the margin of a point is its distance to the nearest unreached voxel (capped at 6 cm).
// This is the search behind the rest posture (docs/SIMULATOR.md, "Reachability").
//   sim_workspace [--samples N] [--primitive NAME]...
#include "gesture_learning/common/cli.h"
#include "gesture_learning/ros/settings_params.h"
#include "gesture_learning/sim/config.h"
#include "gesture_learning/sim/world.h"

#include <cmath>
#include <iostream>
#include <random>

using namespace gesture_learning::sim;

namespace {
const char* kUsage = "usage: sim_workspace [--samples N] [--primitive NAME]...\n";
}  // namespace

int main(int argc, char** argv) {
  if (gesture_learning::common::printHelp(argc, argv, kUsage)) return 0;
  long samples = 3000000;
  std::vector<std::string> names;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--samples" && i + 1 < argc) samples = std::stol(argv[++i]);
    else if (a == "--primitive" && i + 1 < argc) names.push_back(argv[++i]);
    else { std::cerr << kUsage; return 2; }
  }
  try {
    const SimConfig cfg = loadSimConfig(gesture_learning::packagePath("config/sim.yaml"));
    const RobotModel model = RobotModel::fromFile(gesture_learning::packagePath("urdf/nao.urdf"));
    const PrimitiveLibrary lib = PrimitiveLibrary::fromFile(gesture_learning::packagePath("config/primitives.yaml"));
    World world(cfg, model, lib);
    if (names.empty()) names = lib.names();
    constexpr int N = 80;          // voxels per axis, 1 cm, torso frame x, y in [-0.4, 0.4], z in [-0.35, 0.45]
    const Eigen::Vector3d lo(-0.4, -0.4, -0.35);
    for (const std::string arm : {"LArm", "RArm"}) {
      const ArmIk& ik = world.arm(arm);
      std::vector<char> grid(N * N * N, 0);
      auto voxel = [&](const Eigen::Vector3d& p, int& i, int& j, int& k) {
        i = static_cast<int>(std::floor((p.x() - lo.x()) * 100)), j = static_cast<int>(std::floor((p.y() - lo.y()) * 100));
        k = static_cast<int>(std::floor((p.z() - lo.z()) * 100));
        return i >= 0 && j >= 0 && k >= 0 && i < N && j < N && k < N;
      };
      std::mt19937 rng(1);
      std::vector<double> q = world.restPosture();
      for (long s = 0; s < samples; ++s) {
        for (int j : ik.activeJoints()) {
          const JointLimits& l = model.joints()[static_cast<std::size_t>(j)];
          q[static_cast<std::size_t>(j)] = l.lower + (l.upper - l.lower) * unitUniform(rng());
        }
        int a, b, c;
        if (voxel(ik.tipPosition(q), a, b, c)) grid[static_cast<std::size_t>((a * N + b) * N + c)] = 1;
      }
      auto margin = [&](const Eigen::Vector3d& p) {
        int i, j, k;
        if (!voxel(p, i, j, k) || !grid[static_cast<std::size_t>((i * N + j) * N + k)]) return 0.0;
        double best = 6;
        for (int a = -6; a <= 6; ++a)
          for (int b = -6; b <= 6; ++b)
            for (int c = -6; c <= 6; ++c) {
              const double d = std::sqrt(a * a + b * b + c * c);
              const int I = i + a, J = j + b, K = k + c;
              if (d < best && (I < 0 || J < 0 || K < 0 || I >= N || J >= N || K >= N || !grid[static_cast<std::size_t>((I * N + J) * N + K)]))
                best = d;
            }
        return best;
      };
      const Eigen::Vector3d start = ik.tipPosition(world.restPosture());
      std::cout << arm << ": rest hand at (" << start.transpose() << ") m, margin " << margin(start) << " cm\n";
      for (const std::string& name : names) {
        const Primitive* p = lib.find(name);
        if (!p) throw std::runtime_error("unknown primitive '" + name + "'");
        for (const Track& tr : p->tracks) {
          if (tr.effector != arm) continue;
          double worst = 1e9;
          for (const Waypoint& w : tr.waypoints)
            worst = std::min(worst, margin(tr.relative ? Eigen::Vector3d(start + w.value) : w.value));
          std::cout << "  " << name << ": smallest waypoint margin " << worst << " cm" << (worst < 1 ? "  (at the edge)" : "") << "\n";
        }
      }
    }
  } catch (const std::exception& e) {
    std::cerr << "sim_workspace: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
