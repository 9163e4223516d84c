#include "gesture_learning/sim/world.h"

#include <btBulletCollisionCommon.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>

namespace gesture_learning::sim {

Eigen::Vector3f ledRgb(LedColour c) {
  switch (c) {
    case LedColour::Red: return {1.0f, 0.08f, 0.05f};
    case LedColour::Green: return {0.1f, 1.0f, 0.15f};
    case LedColour::Blue: return {0.15f, 0.3f, 1.0f};
    case LedColour::White: return {1.0f, 1.0f, 1.0f};
    default: return {0, 0, 0};
  }
}

struct World::Bullet {
  btDefaultCollisionConfiguration configuration;
  btCollisionDispatcher dispatcher{&configuration};
  btDbvtBroadphase broadphase;
  btCollisionWorld world{&dispatcher, &broadphase, &configuration};
};

struct World::Body {
  std::unique_ptr<btCollisionShape> shape;
  btCollisionObject object;
  int robot = 0;
  int visual = 0;               // index into model.visuals()
  Eigen::Vector3f colour;       // after colour jitter
};

namespace {

double gaussian(std::mt19937& rng) {  // Box-Muller on our own uniform: identical across standard libraries
  const double u1 = std::max(1e-12, unitUniform(rng())), u2 = unitUniform(rng());
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
}

btTransform toBullet(const Eigen::Isometry3d& t) {
  const Eigen::Matrix3d& R = t.linear();
  btMatrix3x3 m(static_cast<btScalar>(R(0, 0)), static_cast<btScalar>(R(0, 1)), static_cast<btScalar>(R(0, 2)),
                static_cast<btScalar>(R(1, 0)), static_cast<btScalar>(R(1, 1)), static_cast<btScalar>(R(1, 2)),
                static_cast<btScalar>(R(2, 0)), static_cast<btScalar>(R(2, 1)), static_cast<btScalar>(R(2, 2)));
  const Eigen::Vector3d& p = t.translation();
  return btTransform(m, btVector3(static_cast<btScalar>(p.x()), static_cast<btScalar>(p.y()), static_cast<btScalar>(p.z())));
}

Eigen::Isometry3f fromBullet(const btTransform& t) {
  Eigen::Isometry3f e = Eigen::Isometry3f::Identity();
  const btMatrix3x3& m = t.getBasis();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) e.linear()(r, c) = static_cast<float>(m[r][c]);
  e.translation() = Eigen::Vector3f(static_cast<float>(t.getOrigin().x()), static_cast<float>(t.getOrigin().y()),
                                    static_cast<float>(t.getOrigin().z()));
  return e;
}

}  // namespace

const std::vector<std::string>& World::robotNames() {
  static const std::vector<std::string> names{"demonstrator", "learner"};
  return names;
}

int World::robotIndex(const std::string& name) const {
  for (std::size_t i = 0; i < robots_.size(); ++i)
    if (robots_[i].name == name) return static_cast<int>(i);
  return -1;
}

std::vector<double> restPosture(const SimConfig& config, const RobotModel& model) {
  std::vector<double> rest(model.joints().size(), 0.0);
  for (const auto& kv : config.rest_posture) {
    const int j = model.jointIndex(kv.first);
    if (j < 0) throw std::runtime_error("SimConfig.rest_posture: unknown joint '" + kv.first + "'");
    rest[static_cast<std::size_t>(j)] = kv.second;
  }
  const int head = model.jointIndex("HeadPitch");
  if (head < 0) throw std::runtime_error("robot description lacks joint 'HeadPitch'");
  rest[static_cast<std::size_t>(head)] = config.head_pitch;
  model.clampToLimits(rest);
  return rest;
}

World::World(const SimConfig& config, const RobotModel& model, const PrimitiveLibrary& primitives)
    : config_(config), model_(model), primitives_(&primitives), bullet_(std::make_unique<Bullet>()) {
  if (!(config_.physics_rate > 0 && config_.camera_rate > 0 && config_.distance > 0.2))
    throw std::invalid_argument("SimConfig: physics_rate and camera_rate must be positive and distance > 0.2 m");
  for (const char* j : {"base_x", "base_y", "base_yaw", "HeadPitch"})
    if (model_.jointIndex(j) < 0) throw std::runtime_error(std::string("robot description lacks joint '") + j + "'");
  if (model_.linkIndex("CameraTop_optical_frame") < 0 || model_.linkIndex("torso") < 0)
    throw std::runtime_error("robot description lacks link 'torso' or 'CameraTop_optical_frame'");
  for (const char* a : {"LArm", "RArm"}) arms_[a] = std::make_unique<ArmIk>(model_, "torso", armTipLink(a), armIkJoints(a));
  rest_ = sim::restPosture(config_, model_);
  time_ = config_.start_time;

  std::mt19937 rng(config_.seed);
  const double d = config_.distance;
  for (int i = 0; i < 2; ++i) {
    Robot r;
    r.name = robotNames()[static_cast<std::size_t>(i)];
    r.start_pose = Eigen::Isometry3d::Identity();
    r.start_pose.translation() = Eigen::Vector3d(i == 0 ? -d / 2 : d / 2, 0, 0);
    if (i == 1) r.start_pose.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    r.q = rest_;
    r.q_target = rest_;
    robots_.push_back(std::move(r));
    updatePoses(robots_.back());
  }

  // One kinematic Bullet collision object per URDF shape; robots collide with each other, not with themselves.
  for (int ri = 0; ri < 2; ++ri) {
    for (std::size_t vi = 0; vi < model_.visuals().size(); ++vi) {
      const VisualShape& v = model_.visuals()[vi];
      auto body = std::make_unique<Body>();
      switch (v.kind) {
        case ShapeKind::Box:
          body->shape = std::make_unique<btBoxShape>(btVector3(static_cast<btScalar>(v.size.x() / 2),
                                                               static_cast<btScalar>(v.size.y() / 2),
                                                               static_cast<btScalar>(v.size.z() / 2)));
          break;
        case ShapeKind::Sphere:
          body->shape = std::make_unique<btSphereShape>(static_cast<btScalar>(v.size.x()));
          break;
        case ShapeKind::Cylinder:
          body->shape = std::make_unique<btCylinderShapeZ>(btVector3(static_cast<btScalar>(v.size.x()),
                                                                     static_cast<btScalar>(v.size.x()),
                                                                     static_cast<btScalar>(v.size.y() / 2)));
          break;
      }
      body->object.setCollisionShape(body->shape.get());
      body->object.setCollisionFlags(btCollisionObject::CF_KINEMATIC_OBJECT);
      body->object.setActivationState(DISABLE_DEACTIVATION);
      body->robot = ri;
      body->visual = static_cast<int>(vi);
      body->colour = v.colour;
      if (config_.randomise && !v.led)
        for (int c = 0; c < 3; ++c)
          body->colour[c] = static_cast<float>(std::min(1.0, std::max(0.0, v.colour[c] * (1.0 + config_.colour_jitter * (2 * unitUniform(rng()) - 1)))));
      const int group = 1 << (ri + 1);
      const int mask = 1 << (2 - ri);
      bullet_->world.addCollisionObject(&body->object, group, mask);
      bodies_.push_back(std::move(body));
    }
  }

  room_.min = Eigen::Vector3f(-config_.room_half_size, -config_.room_half_size, 0);
  room_.max = Eigen::Vector3f(config_.room_half_size, config_.room_half_size, config_.room_height);
  if (config_.randomise) {
    const Eigen::Vector3d axis = Eigen::Vector3d(gaussian(rng), gaussian(rng), gaussian(rng)).normalized();
    const double angle = config_.light_direction_jitter * (2 * unitUniform(rng()) - 1);
    const Eigen::Vector3f dir = (Eigen::AngleAxisd(angle, axis) * light_.direction.cast<double>()).cast<float>();
    light_.direction = dir;
    light_.intensity *= static_cast<float>(1.0 + config_.light_intensity_jitter * (2 * unitUniform(rng()) - 1));
    light_.ambient *= static_cast<float>(1.0 + 0.5 * config_.light_intensity_jitter * (2 * unitUniform(rng()) - 1));
    light_.noise_sigma = static_cast<float>(config_.pixel_noise);
    for (int c = 0; c < 3; ++c) {
      room_.floor_colour[c] *= static_cast<float>(1.0 + config_.colour_jitter * (2 * unitUniform(rng()) - 1));
      room_.wall_colour[c] *= static_cast<float>(1.0 + config_.colour_jitter * (2 * unitUniform(rng()) - 1));
    }
  }
  jitter_state_ = config_.seed * 2654435761u + 1u;
  for (auto& b : bodies_) {
    const Robot& r = robots_[static_cast<std::size_t>(b->robot)];
    const VisualShape& v = model_.visuals()[static_cast<std::size_t>(b->visual)];
    b->object.setWorldTransform(toBullet(r.poses[static_cast<std::size_t>(v.link)] * v.origin));
  }
}

World::~World() {
  for (auto& b : bodies_) bullet_->world.removeCollisionObject(&b->object);
}

const ArmIk& World::arm(const std::string& name) const {
  auto it = arms_.find(name);
  if (it == arms_.end()) throw std::invalid_argument("unknown arm '" + name + "' (LArm or RArm)");
  return *it->second;
}

void World::updatePoses(Robot& r) {
  model_.linkPoses(r.q, r.poses);
  for (auto& p : r.poses) p = r.start_pose * p;
}

Eigen::Isometry3d World::linkPose(int robot, int link) const {
  return robots_.at(static_cast<std::size_t>(robot)).poses.at(static_cast<std::size_t>(link));
}

Eigen::Vector3d World::effectorPosition(int robot, const std::string& name) const {
  return arm(name).tipPosition(robots_.at(static_cast<std::size_t>(robot)).q);
}

void World::setJointTargets(int robot, const std::map<std::string, double>& targets) {
  Robot& r = robots_.at(static_cast<std::size_t>(robot));
  for (const auto& kv : targets) {
    const int j = model_.jointIndex(kv.first);
    if (j < 0) throw std::invalid_argument("unknown joint '" + kv.first + "'");
    r.q_target[static_cast<std::size_t>(j)] = kv.second;
  }
  model_.clampToLimits(r.q_target);
}

bool World::cameraDue() const {
  // Frame k belongs to the first step whose time reaches k / camera_rate (every 4th step at 120/30 Hz; rates that
  // do not divide evenly still average out to camera_rate).
  if (steps_ == 0) return true;
  const double ratio = config_.camera_rate / config_.physics_rate;
  return std::floor(static_cast<double>(steps_) * ratio + 1e-9) > std::floor(static_cast<double>(steps_ - 1) * ratio + 1e-9);
}

std::string World::checkReachable(const Primitive& p, const std::vector<double>& q0) const {
  for (std::size_t ti = 0; ti < p.tracks.size(); ++ti) {
    const Track& tr = p.tracks[ti];
    if (tr.isBase()) continue;
    const ArmIk& ik = arm(tr.effector);
    std::vector<double> q = q0;
    const Eigen::Vector3d start = ik.tipPosition(q0);
    Eigen::Vector3d prev = start;
    for (std::size_t wi = 0; wi < tr.waypoints.size(); ++wi) {
      const Eigen::Vector3d goal = tr.relative ? Eigen::Vector3d(start + tr.waypoints[wi].value) : tr.waypoints[wi].value;
      IkResult res;
      for (int k = 1; k <= 10; ++k) res = ik.solve(prev + (goal - prev) * (k / 10.0), q, rest_, config_.ik_tolerance);
      if (!res.reached) {
        std::ostringstream os;
        os.precision(3);
        os << "primitive '" << p.name << "': waypoint " << wi << " of track " << tr.effector << " at (" << goal.x()
           << ", " << goal.y() << ", " << goal.z() << ") m in the torso frame is unreachable (IK error "
           << res.error * 100 << " cm > " << config_.ik_tolerance * 100 << " cm)";
        return os.str();
      }
      prev = goal;
    }
  }
  return "";
}

std::string World::checkPrimitive(int robot, const std::string& name) const {
  if (robot < 0 || robot >= static_cast<int>(robots_.size())) return "unknown robot index " + std::to_string(robot);
  if (primitives_->find(name)) return "";
  std::string known;
  for (const auto& n : primitives_->names()) known += (known.empty() ? "" : ", ") + n;
  return "unknown primitive '" + name + "' (known: " + known + ")";
}

std::string World::startPrimitive(int robot, const std::string& name, std::uint32_t seed, bool perturb) {
  const std::string unknown = checkPrimitive(robot, name);
  if (!unknown.empty()) return unknown;
  Robot& r = robots_[static_cast<std::size_t>(robot)];
  const Primitive* p = primitives_->find(name);
  if (r.exec)
    return "robot '" + r.name + "' is already executing '" + r.status.primitive + "' (execution " +
           std::to_string(r.status.execution_id) + "); goals are not queued, send it after that one ends";
  Primitive prim = *p;
  std::string unreachable = checkReachable(prim, r.q);
  if (!unreachable.empty()) return unreachable;   // the primitive itself asks for the impossible
  if (perturb) {
    // The thesis' +-2 cm can push a waypoint near the workspace edge out of reach (the real NAOqi then stopped
    // short). Here the perturbation is halved until the primitive is reachable again, so the same seed always
    // gives the same, executable waypoints.
    const Primitive noisy = primitives_->perturbed(*p, seed);
    for (int halvings = 0; halvings < 6; ++halvings) {
      const double f = std::ldexp(1.0, -halvings);
      Primitive candidate = *p;
      for (std::size_t ti = 0; ti < candidate.tracks.size(); ++ti)
        for (std::size_t wi = 0; wi < candidate.tracks[ti].waypoints.size(); ++wi)
          candidate.tracks[ti].waypoints[wi].value += f * (noisy.tracks[ti].waypoints[wi].value - p->tracks[ti].waypoints[wi].value);
      if (checkReachable(candidate, r.q).empty()) {
        prim = candidate;
        break;
      }
    }
  }

  auto e = std::make_unique<Execution>();
  e->primitive = prim;
  e->t0 = time_;
  e->q_start = r.q;
  r.q_target = r.q;
  for (const Track& tr : prim.tracks)
    if (!tr.isBase()) e->start_xyz[tr.effector] = arm(tr.effector).tipPosition(r.q);
  e->next_check.assign(prim.tracks.size(), 0);
  r.exec = std::move(e);
  r.status = ExecutionStatus();
  r.status.running = true;
  r.status.primitive = name;
  r.status.execution_id = ++r.executions;
  r.status.seed = seed;
  r.status.start = time_;
  PrimitiveEventData ev;
  ev.robot = r.name;
  ev.primitive = name;
  ev.started = true;
  ev.execution_id = r.status.execution_id;
  ev.seed = seed;
  ev.time = time_;
  events_.push_back(ev);
  return "";
}

void World::finish(Robot& r, bool success, const std::string& message) {
  r.status.running = false;
  r.status.finished = true;
  r.status.success = success;
  r.status.message = message;
  r.status.end = time_;
  r.status.progress = 1.0;
  PrimitiveEventData ev;
  ev.robot = r.name;
  ev.primitive = r.status.primitive;
  ev.started = false;
  ev.execution_id = r.status.execution_id;
  ev.seed = r.status.seed;
  ev.success = success;
  ev.message = message;
  ev.time = time_;
  events_.push_back(ev);
  r.exec.reset();
}

void World::cancelPrimitive(int robot, const std::string& why) {
  Robot& r = robots_.at(static_cast<std::size_t>(robot));
  if (!r.exec) return;
  r.q_target = r.exec->q_start;   // go back to where it started
  finish(r, false, why);
}

std::vector<PrimitiveEventData> World::takeEvents() {
  std::vector<PrimitiveEventData> out;
  out.swap(events_);
  return out;
}

void World::setLeds(int robot, LedColour colour, double duration) {
  Robot& r = robots_.at(static_cast<std::size_t>(robot));
  r.led = colour;
  r.led_until = (duration > 0 && colour != LedColour::Off) ? time_ + duration : 0.0;
}

void World::control(Robot& r, int index) {
  if (!r.exec) return;
  Execution& e = *r.exec;
  const Primitive& p = e.primitive;
  const double tau = time_ - e.t0;
  const double peak = p.peakTime();
  const int bx = model_.jointIndex("base_x"), by = model_.jointIndex("base_y"), byaw = model_.jointIndex("base_yaw");
  if (tau <= peak + 1e-9) {
    for (std::size_t ti = 0; ti < p.tracks.size(); ++ti) {
      const Track& tr = p.tracks[ti];
      // segment: from (0, start) through the waypoints; hold the last one
      const Eigen::Vector3d value =
          tr.valueAt(tau, tr.isBase() || tr.relative ? Eigen::Vector3d::Zero() : e.start_xyz[tr.effector]);
      if (tr.isBase()) {
        // base pose relative to where the primitive started, expressed in the start frame of the robot
        const double x0 = e.q_start[static_cast<std::size_t>(bx)], y0 = e.q_start[static_cast<std::size_t>(by)];
        const double yaw0 = e.q_start[static_cast<std::size_t>(byaw)];
        r.q_target[static_cast<std::size_t>(bx)] = x0 + std::cos(yaw0) * value.x() - std::sin(yaw0) * value.y();
        r.q_target[static_cast<std::size_t>(by)] = y0 + std::sin(yaw0) * value.x() + std::cos(yaw0) * value.y();
        r.q_target[static_cast<std::size_t>(byaw)] = yaw0 + value.z();
      } else {
        const Eigen::Vector3d goal = tr.relative ? Eigen::Vector3d(e.start_xyz[tr.effector] + value) : value;
        arm(tr.effector).solve(goal, r.q_target, rest_, config_.ik_tolerance, 30);
      }
      // waypoint reached? checked on the actual (not the commanded) joints when its time has come
      while (e.next_check[ti] < tr.waypoints.size() && tau >= tr.waypoints[e.next_check[ti]].t - 1e-9) {
        const Waypoint& w = tr.waypoints[e.next_check[ti]];
        double err = 0.0;
        if (tr.isBase()) {
          err = std::hypot(r.q[static_cast<std::size_t>(bx)] - r.q_target[static_cast<std::size_t>(bx)],
                           r.q[static_cast<std::size_t>(by)] - r.q_target[static_cast<std::size_t>(by)]);
        } else {
          const Eigen::Vector3d goal = tr.relative ? Eigen::Vector3d(e.start_xyz[tr.effector] + w.value) : w.value;
          err = (arm(tr.effector).tipPosition(r.q) - goal).norm();
        }
        e.worst_error = std::max(e.worst_error, err);
        ++e.next_check[ti];
      }
    }
    r.status.waypoint = static_cast<int>(e.next_check.empty() ? 0 : e.next_check[0]);
  } else {
    if (!e.peak_reached) {
      e.peak_reached = true;
      e.q_peak = r.q_target;
    }
    const double s = p.return_time > 0 ? smoothstep((tau - peak) / p.return_time) : 1.0;
    for (std::size_t j = 0; j < r.q_target.size(); ++j) r.q_target[j] = e.q_peak[j] + (e.q_start[j] - e.q_peak[j]) * s;
  }
  r.status.progress = std::min(1.0, tau / std::max(1e-9, p.duration()));
  if (tau >= p.duration() - 1e-9) {
    const bool ok = e.worst_error <= config_.tracking_tolerance;
    std::ostringstream os;
    os.precision(3);
    if (!ok) os << "an effector missed a waypoint by " << e.worst_error * 100 << " cm (tolerance "
                << config_.tracking_tolerance * 100 << " cm)";
    else os << "every waypoint reached (worst error " << e.worst_error * 100 << " cm)";
    finish(r, ok, os.str());
  }
}

void World::step() {
  const double dt = 1.0 / config_.physics_rate;
  time_ = config_.start_time + static_cast<double>(++steps_) * dt;   // no drift from summing dt
  for (std::size_t i = 0; i < robots_.size(); ++i) {
    Robot& r = robots_[i];
    if (r.led_until > 0 && time_ >= r.led_until) r.led = LedColour::Off, r.led_until = 0;
    control(r, static_cast<int>(i));
    // joint position control: move towards the target at no more than the URDF velocity, within the limits
    model_.clampToLimits(r.q_target);
    for (std::size_t j = 0; j < r.q.size(); ++j) {
      const double vmax = model_.joints()[j].velocity * dt;
      r.q[j] += std::min(vmax, std::max(-vmax, r.q_target[j] - r.q[j]));
    }
    model_.clampToLimits(r.q);
    updatePoses(r);
  }
  for (auto& b : bodies_) {
    const Robot& r = robots_[static_cast<std::size_t>(b->robot)];
    const VisualShape& v = model_.visuals()[static_cast<std::size_t>(b->visual)];
    b->object.setWorldTransform(toBullet(r.poses[static_cast<std::size_t>(v.link)] * v.origin));
  }
  bullet_->world.performDiscreteCollisionDetection();
  contacts_ = 0;
  for (int m = 0; m < bullet_->dispatcher.getNumManifolds(); ++m) {
    const btPersistentManifold* man = bullet_->dispatcher.getManifoldByIndexInternal(m);
    for (int c = 0; c < man->getNumContacts(); ++c)
      if (man->getContactPoint(c).getDistance() <= 0) ++contacts_;
  }
}

PinholeCamera World::camera(int robot) const {
  PinholeCamera cam = PinholeCamera::fromFov(config_.image_width, config_.image_height, config_.hfov_deg * M_PI / 180.0,
                                             config_.vfov_deg * M_PI / 180.0);
  cam.pose = linkPose(robot, model_.linkIndex("CameraTop_optical_frame")).cast<float>();
  return cam;
}

void World::updateShadows() {
  room_.blobs.clear();
  const int torso = model_.linkIndex("torso");
  for (std::size_t i = 0; i < robots_.size(); ++i) {
    const Eigen::Vector3d t = robots_[i].poses[static_cast<std::size_t>(torso)].translation();
    room_.blobs.emplace_back(static_cast<float>(t.x()), static_cast<float>(t.y()), 0.17f);
  }
}

void World::prepareView(int robot, View& view) {
  std::vector<RenderShape>& shapes = view.shapes;
  shapes.clear();
  for (const auto& b : bodies_) {
    const VisualShape& v = model_.visuals()[static_cast<std::size_t>(b->visual)];
    if (b->robot == robot && v.part == BodyPart::Head) continue;   // the camera sits inside its own head
    RenderShape s;
    const btCollisionShape* shape = b->object.getCollisionShape();
    switch (shape->getShapeType()) {
      case SPHERE_SHAPE_PROXYTYPE:
        s.kind = ShapeKind::Sphere;
        s.half = Eigen::Vector3f::Constant(static_cast<float>(static_cast<const btSphereShape*>(shape)->getRadius()));
        break;
      case BOX_SHAPE_PROXYTYPE: {
        const btVector3 h = static_cast<const btBoxShape*>(shape)->getHalfExtentsWithMargin();
        s.kind = ShapeKind::Box;
        s.half = Eigen::Vector3f(static_cast<float>(h.x()), static_cast<float>(h.y()), static_cast<float>(h.z()));
        break;
      }
      case CYLINDER_SHAPE_PROXYTYPE: {
        const btVector3 h = static_cast<const btCylinderShape*>(shape)->getHalfExtentsWithMargin();
        s.kind = ShapeKind::Cylinder;
        s.half = Eigen::Vector3f(static_cast<float>(h.x()), static_cast<float>(h.z()), 0.0f);
        break;
      }
      default:
        continue;
    }
    s.pose = fromBullet(b->object.getWorldTransform());
    s.colour = b->colour;
    const LedColour led = robots_[static_cast<std::size_t>(b->robot)].led;
    if (v.led && led != LedColour::Off) {
      s.colour = 0.25f * ledRgb(led);
      s.emissive = 0.8f * ledRgb(led);
    }
    s.tag = tagOf(b->robot, v.part);
    shapes.push_back(s);
  }
  PinholeCamera& cam = view.camera;
  cam = camera(robot);
  Lighting& light = view.light;
  light = light_;
  ++frames_;
  if (config_.randomise) {
    std::mt19937 rng(jitter_state_ ^ static_cast<std::uint32_t>(steps_ * 2654435761ull) ^ static_cast<std::uint32_t>(robot * 97));
    const Eigen::Vector3d rot(gaussian(rng), gaussian(rng), gaussian(rng));
    const Eigen::Vector3d trans(gaussian(rng), gaussian(rng), gaussian(rng));
    Eigen::Isometry3f jitter = Eigen::Isometry3f::Identity();
    const double angle = rot.norm() * config_.camera_jitter_rotation;
    if (rot.norm() > 1e-12)
      jitter.linear() = Eigen::AngleAxisf(static_cast<float>(angle), rot.normalized().cast<float>()).toRotationMatrix();
    jitter.translation() = (trans * config_.camera_jitter_translation).cast<float>();
    cam.pose = cam.pose * jitter;
    light.noise_seed = rng();
  }
}

void World::renderView(int robot, const View& view, std::uint8_t* rgb, std::uint16_t* tags) {
  RenderTarget target;
  target.width = view.camera.width;
  target.height = view.camera.height;
  target.rgb = rgb;
  target.tags = tags;
  renderers_[robot].render(view.shapes, room_, view.camera, view.light, target);
}

void World::renderCamera(int robot, std::uint8_t* rgb, std::uint16_t* tags) {
  if (robot != 0 && robot != 1)
    throw std::invalid_argument("renderCamera: no robot " + std::to_string(robot) + " (0 demonstrator, 1 learner)");
  if (!rgb) throw std::invalid_argument("renderCamera: no rgb buffer");
  std::array<std::uint8_t*, 2> rgbs{nullptr, nullptr};
  std::array<std::uint16_t*, 2> tag_buffers{nullptr, nullptr};
  rgbs[static_cast<std::size_t>(robot)] = rgb;
  tag_buffers[static_cast<std::size_t>(robot)] = tags;
  renderCameras(rgbs, tag_buffers);
}

void World::renderCameras(const std::array<std::uint8_t*, 2>& rgb, const std::array<std::uint16_t*, 2>& tags) {
  updateShadows();
  for (int r = 0; r < 2; ++r)
    if (rgb[r]) prepareView(r, views_[r]);   // here, not in a thread: it counts frames and draws the jitter
  if (!rgb[0] || !rgb[1]) {
    for (int r = 0; r < 2; ++r)
      if (rgb[r]) renderView(r, views_[r], rgb[r], tags[r]);
    return;
  }
  // The two renderers share only const data (room, views): the demonstrator's camera on a second thread. A thread
  // per frame costs tens of microseconds against milliseconds of rendering, so no pool is kept.
  std::exception_ptr demonstrator_error;
  std::thread demonstrator([&] {
    try {
      renderView(0, views_[0], rgb[0], tags[0]);
    } catch (...) {
      demonstrator_error = std::current_exception();
    }
  });
  try {
    renderView(1, views_[1], rgb[1], tags[1]);
  } catch (...) {
    demonstrator.join();
    throw;
  }
  demonstrator.join();
  if (demonstrator_error) std::rethrow_exception(demonstrator_error);
}

ImageBox World::box(const std::uint16_t* tags, int width, int height, int observed, BodyPart part) {
  ImageBox b;
  const std::uint16_t tag = tagOf(observed, part);
  b.x0 = width;
  b.y0 = height;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      if (tags[static_cast<std::size_t>(y) * width + x] == tag) {
        b.x0 = std::min(b.x0, x), b.x1 = std::max(b.x1, x);
        b.y0 = std::min(b.y0, y), b.y1 = std::max(b.y1, y);
        ++b.pixels;
      }
  b.visible = b.pixels > 0;
  if (!b.visible) b.x0 = b.y0 = b.x1 = b.y1 = 0;
  return b;
}

}  // namespace gesture_learning::sim
