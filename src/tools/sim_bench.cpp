// sim_bench: measures the simulator core for bench/sim.py (no ROS).
//   sim_bench render [--frames N]        median ms per 320x240 frame, one camera, one core (learner watching hit)
//   sim_bench rtf [--seconds S]          real-time factor: two robots, both cameras at 30 Hz (rendered at once, one
//                                        core each, as the nodelet does), physics at the configured rate, primitives
//                                        running back to back (headless)
// Prints one line "key value" per measurement. Exits non-zero on error.
#include "gesture_learning/common/cli.h"
#include "gesture_learning/ros/settings_params.h"
#include "gesture_learning/sim/config.h"
#include "gesture_learning/sim/world.h"

#include <algorithm>
#include <chrono>
#include <iostream>
#include <string>
#include <vector>

using namespace gesture_learning::sim;
using Clock = std::chrono::steady_clock;

namespace {
const char* kUsage = "usage: sim_bench render|rtf [--frames N] [--seconds S] [--randomise]\n"
                     "  render: median ms per 320x240 frame, one camera, one core\n"
                     "  rtf: real-time factor of two robots with both cameras, primitives back to back\n";
}  // namespace

int main(int argc, char** argv) {
  if (gesture_learning::common::printHelp(argc, argv, kUsage)) return 0;
  if (argc < 2) {
    std::cerr << kUsage;
    return 2;
  }
  const std::string mode = argv[1];
  int frames = 300;
  double seconds = 30.0;
  bool randomise = false;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--frames" && i + 1 < argc) frames = std::stoi(argv[++i]);
    else if (a == "--seconds" && i + 1 < argc) seconds = std::stod(argv[++i]);
    else if (a == "--randomise") randomise = true;
    else { std::cerr << "sim_bench: unknown argument " << a << "\n"; return 2; }
  }
  try {
    SimConfig cfg = loadSimConfig(gesture_learning::packagePath("config/sim.yaml"));
    cfg.randomise = randomise;
    const RobotModel model = RobotModel::fromFile(gesture_learning::packagePath("urdf/nao.urdf"));
    const PrimitiveLibrary lib = PrimitiveLibrary::fromFile(gesture_learning::packagePath("config/primitives.yaml"));
    World world(cfg, model, lib);
    std::vector<std::uint8_t> rgb(static_cast<std::size_t>(cfg.image_width) * cfg.image_height * 3), rgb2(rgb.size());
    const std::vector<std::string> gestures = lib.names("gesture"), reactions = lib.names("reaction");
    if (mode == "render") {
      world.startPrimitive(0, "hit", 1, false);
      std::vector<double> ms;
      for (int f = 0; f < frames; ++f) {
        for (int k = 0; k < 4; ++k) world.step();
        if (!world.status(0).running) world.startPrimitive(0, "hit", static_cast<std::uint32_t>(f), true);
        const auto t0 = Clock::now();
        world.renderCamera(1, rgb.data());
        ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
      }
      std::sort(ms.begin(), ms.end());
      std::cout << "render_ms_median " << ms[ms.size() / 2] << "\nrender_ms_p90 " << ms[ms.size() * 9 / 10]
                << "\nframes " << ms.size() << "\n";
    } else if (mode == "rtf") {
      const auto t0 = Clock::now();
      std::size_t gi = 0, ri = 0, rendered = 0;
      const double t_start = world.time();
      while (world.time() - t_start < seconds) {
        if (!world.status(0).running) { ++gi; world.startPrimitive(0, gestures[gi % gestures.size()], static_cast<std::uint32_t>(gi), true); }
        if (!world.status(1).running) { ++ri; world.startPrimitive(1, reactions[ri % reactions.size()], static_cast<std::uint32_t>(ri), true); }
        world.step();
        world.takeEvents();
        if (world.cameraDue()) {
          world.renderCameras({rgb.data(), rgb2.data()});   // as the nodelet does: one core per camera
          rendered += 2;
        }
      }
      const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
      std::cout << "real_time_factor " << (world.time() - t_start) / wall << "\nsim_seconds " << world.time() - t_start
                << "\nwall_seconds " << wall << "\nframes " << rendered << "\n";
    } else {
      std::cerr << "sim_bench: unknown mode " << mode << "\n";
      return 2;
    }
  } catch (const std::exception& e) {
    std::cerr << "sim_bench: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
