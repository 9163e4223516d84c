// render_views: renders what the two robots' top cameras see while one of them performs a primitive, and writes
// the ground truth a perception pipeline needs (image boxes of the observed robot's head and torso, LED state).
//
//   rosrun gesture_learning render_views --primitive hit --time 1.5 --out DIR [--seed N] [--randomise]
//       [--robot demonstrator|learner] [--leds COLOUR] [--distance M] [--perturb] [--sequence]
//       [--config FILE] [--urdf FILE] [--primitives FILE]
//
// Writes DIR/learner_view.png, DIR/demonstrator_view.png and DIR/ground_truth.yaml (with --sequence: one PNG
// pair per camera frame from the start to --time, and one ground-truth entry per frame). Exits non-zero on error.
#include "gesture_learning/common/cli.h"
#include "gesture_learning/ros/settings_params.h"
#include "gesture_learning/sim/config.h"
#include "gesture_learning/sim/world.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

using namespace gesture_learning::sim;

namespace {

const char* kUsage =
    "usage: render_views --primitive NAME [--time S] --out DIR [--seed N] [--randomise] [--robot NAME]\n"
    "       [--leds off|red|green|blue|white] [--distance M] [--perturb] [--sequence]\n"
    "       [--config config/sim.yaml] [--urdf urdf/nao.urdf] [--primitives config/primitives.yaml]\n";

void usage() { std::cerr << kUsage; }  // after a bad argument: on stderr

LedColour parseColour(const std::string& s) {
  if (s == "off") return LedColour::Off;
  if (s == "red") return LedColour::Red;
  if (s == "green") return LedColour::Green;
  if (s == "blue") return LedColour::Blue;
  if (s == "white") return LedColour::White;
  throw std::runtime_error("--leds: unknown colour '" + s + "' (off, red, green, blue, white)");
}

const char* colourName(LedColour c) {
  static const char* names[] = {"off", "red", "green", "blue", "white"};
  return names[static_cast<int>(c)];
}

void emitBox(YAML::Emitter& y, const char* key, const ImageBox& b) {
  y << YAML::Key << key << YAML::Value << YAML::BeginMap;
  y << YAML::Key << "visible" << YAML::Value << b.visible;
  y << YAML::Key << "x" << YAML::Value << b.x0 << YAML::Key << "y" << YAML::Value << b.y0;
  y << YAML::Key << "width" << YAML::Value << (b.visible ? b.x1 - b.x0 + 1 : 0);
  y << YAML::Key << "height" << YAML::Value << (b.visible ? b.y1 - b.y0 + 1 : 0);
  y << YAML::Key << "pixels" << YAML::Value << b.pixels << YAML::EndMap;
}

}  // namespace

int main(int argc, char** argv) {
  if (gesture_learning::common::printHelp(argc, argv, kUsage)) return 0;
  std::string primitive, out, robot_name, leds = "off";
  std::string config_path, urdf_path, primitives_path;  // "" = the package's own (packagePath, after parsing)
  double at = -1.0, distance = -1.0;
  long seed = -1;
  bool randomise = false, perturb = false, sequence = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) { std::cerr << "render_views: " << a << " needs a value\n"; usage(); std::exit(2); }
      return argv[++i];
    };
    try {
      if (a == "--primitive") primitive = next();
      else if (a == "--time") at = std::stod(next());
      else if (a == "--out") out = next();
      else if (a == "--seed") seed = std::stol(next());
      else if (a == "--randomise" || a == "--randomize") randomise = true;
      else if (a == "--perturb") perturb = true;
      else if (a == "--sequence") sequence = true;
      else if (a == "--robot") robot_name = next();
      else if (a == "--leds") leds = next();
      else if (a == "--distance") distance = std::stod(next());
      else if (a == "--config") config_path = next();
      else if (a == "--urdf") urdf_path = next();
      else if (a == "--primitives") primitives_path = next();
      else { std::cerr << "render_views: unknown argument " << a << "\n"; usage(); return 2; }
    } catch (const std::logic_error&) {
      std::cerr << "render_views: bad number for " << a << "\n";
      return 2;
    }
  }
  if (primitive.empty() || out.empty()) { usage(); return 2; }
  try {
    if (config_path.empty()) config_path = gesture_learning::packagePath("config/sim.yaml");
    if (urdf_path.empty()) urdf_path = gesture_learning::packagePath("urdf/nao.urdf");
    if (primitives_path.empty()) primitives_path = gesture_learning::packagePath("config/primitives.yaml");
    SimConfig cfg = loadSimConfig(config_path);
    if (seed >= 0) cfg.seed = static_cast<std::uint32_t>(seed);
    if (randomise) cfg.randomise = true;
    if (distance > 0) cfg.distance = distance;
    const RobotModel model = RobotModel::fromFile(urdf_path);
    const PrimitiveLibrary lib = PrimitiveLibrary::fromFile(primitives_path);
    const Primitive* p = lib.find(primitive);
    if (!p) throw std::runtime_error("unknown primitive '" + primitive + "' in " + primitives_path);
    if (robot_name.empty()) robot_name = p->role == "reaction" ? "learner" : "demonstrator";
    World world(cfg, model, lib);
    const int performer = world.robotIndex(robot_name);
    if (performer < 0) throw std::runtime_error("--robot: unknown robot '" + robot_name + "' (demonstrator, learner)");
    const int observer = 1 - performer;
    if (at < 0) at = p->peakTime();
    world.setLeds(performer, parseColour(leds), 0.0);
    const std::string err = world.startPrimitive(performer, primitive, static_cast<std::uint32_t>(cfg.seed), perturb);
    if (!err.empty()) throw std::runtime_error(err);
    std::filesystem::create_directories(out);

    const int W = cfg.image_width, H = cfg.image_height;
    cv::Mat rgb(H, W, CV_8UC3), bgr;
    std::vector<std::uint16_t> tags(static_cast<std::size_t>(W) * H);
    YAML::Emitter y;
    y << YAML::BeginMap;
    y << YAML::Key << "primitive" << YAML::Value << primitive << YAML::Key << "performer" << YAML::Value << robot_name;
    y << YAML::Key << "seed" << YAML::Value << cfg.seed << YAML::Key << "randomise" << YAML::Value << cfg.randomise;
    y << YAML::Key << "perturb" << YAML::Value << perturb << YAML::Key << "distance" << YAML::Value << cfg.distance;
    const PinholeCamera cam = world.camera(0);
    y << YAML::Key << "camera" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "width" << YAML::Value << W
      << YAML::Key << "height" << YAML::Value << H << YAML::Key << "fx" << YAML::Value << cam.fx << YAML::Key << "fy"
      << YAML::Value << cam.fy << YAML::Key << "cx" << YAML::Value << cam.cx << YAML::Key << "cy" << YAML::Value << cam.cy
      << YAML::EndMap;
    y << YAML::Key << "frames" << YAML::Value << YAML::BeginSeq;
    const double start = world.time();
    int frame = 0;
    auto capture = [&](bool numbered) {
      for (int viewer : {observer, performer}) {
        world.renderCamera(viewer, rgb.data, tags.data());
        cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
        const std::string who = World::robotNames()[static_cast<std::size_t>(viewer)];
        char name[64];
        if (numbered) std::snprintf(name, sizeof name, "%s_view_%04d.png", who.c_str(), frame);
        else std::snprintf(name, sizeof name, "%s_view.png", who.c_str());
        if (!cv::imwrite(out + "/" + name, bgr)) throw std::runtime_error("cannot write " + out + "/" + name);
        const int seen = 1 - viewer;
        y << YAML::BeginMap;
        y << YAML::Key << "image" << YAML::Value << name;
        y << YAML::Key << "time" << YAML::Value << world.time() - start;
        y << YAML::Key << "viewer" << YAML::Value << who;
        y << YAML::Key << "observed" << YAML::Value << World::robotNames()[static_cast<std::size_t>(seen)];
        emitBox(y, "head", World::box(tags.data(), W, H, seen, BodyPart::Head));
        emitBox(y, "torso", World::box(tags.data(), W, H, seen, BodyPart::Torso));
        y << YAML::Key << "observed_leds" << YAML::Value << colourName(world.leds(seen));
        y << YAML::EndMap;
      }
      ++frame;
    };
    const long steps = std::lround(at * cfg.physics_rate);
    if (sequence) capture(true);
    for (long s = 0; s < steps; ++s) {
      world.step();
      if (sequence && world.cameraDue()) capture(true);
    }
    if (!sequence) capture(false);
    y << YAML::EndSeq << YAML::EndMap;
    std::ofstream gt(out + "/ground_truth.yaml");
    gt << y.c_str() << "\n";
    if (!gt) throw std::runtime_error("cannot write " + out + "/ground_truth.yaml");
    std::cout << "render_views: " << primitive << " by " << robot_name << " at t=" << at << " s -> " << out << " ("
              << frame << (sequence ? " frames" : " frame") << " per camera)\n";
  } catch (const std::exception& e) {
    std::cerr << "render_views: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
