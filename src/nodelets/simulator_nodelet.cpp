// Simulator: the two-NAO world (src/sim) as a nodelet. Steps the core in its own thread at a fixed rate, paced by
// ~real_time_factor (0 = as fast as possible; in lockstep with the in-process image consumers, ~wait_for_consumers
// and ~pipelined), and publishes, per robot <r> in {demonstrator, learner}:
//   /<r>/camera/image_raw, /<r>/camera/camera_info (30 Hz sim time; images are fresh shared_ptrs, registered in
//   ImageProvenance and never touched after publish, so consumers in the same manager get them without a copy),
//   /<r>/joint_states, /<r>/leds (LedState), tf (frames "<r>/<link>": moving joints and <r>/odom ->
//   <r>/base_footprint on /tf, fixed joints and world -> <r>/odom once on /tf_static), /<r>/robot_description;
// and /clock, /primitive_events (ground truth), /led_markers (rviz). Serves /<r>/execute_primitive
// (ExecutePrimitive action: a goal that arrives while one runs is rejected, never queued or preempting) and
// /<r>/set_leds (SetLeds); both take a start_at in simulated time. Bad requests get a clear result; the simulation
// keeps running. The primitives file is re-read at each goal when it changed on disk. With ~hold_for_decisions, the
// decision barrier (common/decision_barrier.h): the clock stops before a step while a decision due by then is
// pending; ~decide (Decide) answers and opens decisions, ~pending_decisions (latched) says which it waits for.
// Diagnostics (/diagnostics, once a wall second): "<name>: simulator" (ERROR when it cannot start), "<name>:
// <robot> camera" (published frames per simulated second against camera_rate; OK while nobody watches it) and
// "<name>: lockstep" (waits for the in-process consumers, their wall time, and the waits that hit
// consumer_timeout: WARN while that happens).
#include "gesture_learning/Decide.h"
#include "gesture_learning/ExecutePrimitiveAction.h"
#include "gesture_learning/PendingDecisions.h"
#include "gesture_learning/SetLeds.h"
#include "gesture_learning/common/decision_barrier.h"
#include "gesture_learning/common/image_provenance.h"
#include "gesture_learning/ros/msg_conversion.h"
#include "gesture_learning/ros/settings_params.h"
#include "gesture_learning/sim/config.h"
#include "gesture_learning/sim/world.h"

#include <actionlib/server/action_server.h>
#include <diagnostic_updater/diagnostic_updater.h>
#include <diagnostic_updater/update_functions.h>
#include <geometry_msgs/TransformStamped.h>
#include <image_transport/image_transport.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/image_encodings.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>
#include <visualization_msgs/MarkerArray.h>

#include <boost/bind/bind.hpp>
#include <boost/make_shared.hpp>
#include <array>
#include <atomic>
#include <chrono>
#include <memory>
#include <mutex>
#include <optional>
#include <pluginlib/class_list_macros.hpp>
#include <thread>

namespace gesture_learning {

namespace {

using ActionServer = actionlib::ActionServer<ExecutePrimitiveAction>;
using GoalHandle = ActionServer::GoalHandle;


}  // namespace

class SimulatorNodelet : public nodelet::Nodelet {
 public:
  ~SimulatorNodelet() override {
    running_ = false;
    if (thread_.joinable()) thread_.join();
  }

 private:
  struct RobotIo {
    std::string name;
    // The camera through image_transport (the standard image interface: compressed or other transports when their
    // plugins are installed); its raw transport passes the shared_ptr on, so in-process consumers still get the
    // very image without a copy (the provenance registry proves it).
    image_transport::Publisher image;
    ros::Publisher info, joints, leds;
    std::string image_topic;
    std::uint32_t seq = 0;
    std::uint32_t published_seq = 0;  // seq of the last image published, until its consumers are done (0: none)
    sensor_msgs::ImagePtr rendered;      // the next frame's image, rendered but not yet published
    sensor_msgs::CameraInfoPtr rendered_info;
    std::unique_ptr<ActionServer> server;
    ros::ServiceServer set_leds;
    std::optional<GoalHandle> goal;     // the running goal, if any
    std::uint32_t goal_execution = 0;
    // A goal accepted with a start_at still ahead, started by the loop at the step nearest that time. Scheduling
    // lives here, not in sim::World: the world starts primitives when told; *when* a goal arrives is an artefact of
    // ROS and wall-clock delays, which this adapter absorbs so that the simulated timeline does not depend on them.
    std::optional<GoalHandle> scheduled;
    struct LedChange {
      sim::LedColour colour;
      double duration, start_at;
    };
    std::optional<LedChange> scheduled_leds;   // the same for a SetLeds with a start_at still ahead
    int last_led = -1;
  };

  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    updater_ = std::make_unique<diagnostic_updater::Updater>(nh, pnh, getName());
    updater_->setHardwareID("none");
    updater_->add("simulator", this, &SimulatorNodelet::diagnoseSimulator);
    diagnostics_timer_ = nh.createWallTimer(ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) {
      updater_->force_update();  // wall time: diagnostics go on while the simulated clock stands still
    });
    sim::SimSettings settings;
    const sim::SimConfig& c = settings.world;
    try {
      common::SettingGroup group = sim::simSettings(settings);
      readSettingsParams(pnh, group);
      sim::validateSimConfig(c, "ROS parameters of " + pnh.getNamespace());
      options_ = settings.nodelet;
      const std::string& urdf = options_.urdf_file, &primitives = options_.primitives_file;
      model_ = std::make_unique<sim::RobotModel>(
          sim::RobotModel::fromFile(urdf.empty() ? packagePath("urdf/nao.urdf") : urdf));
      primitives_ = std::make_unique<sim::PrimitiveFile>(
          primitives.empty() ? packagePath("config/primitives.yaml") : primitives);
      world_ = std::make_unique<sim::World>(c, *model_, primitives_->library());
      // joint_states carry the robot's joints, as a NAO's do; the planar base is the tf odom -> base_footprint
      for (std::size_t j = 0; j < model_->joints().size(); ++j) {
        if (model_->joints()[j].planar_base) continue;
        joint_names_.push_back(model_->joints()[j].name);
        joint_indices_.push_back(j);
      }
    } catch (const std::exception& e) {
      NODELET_FATAL("Simulator: cannot start: %s", e.what());
      std::lock_guard<std::mutex> lock(diagnostics_mutex_);
      start_error_ = std::string("cannot start: ") + e.what();
      return;
    }

    clock_pub_ = nh.advertise<rosgraph_msgs::Clock>("/clock", 10);
    events_pub_ = nh.advertise<PrimitiveEvent>("primitive_events", 50, true);
    markers_pub_ = nh.advertise<visualization_msgs::MarkerArray>("led_markers", 2);
    robots_.resize(2);
    for (int r = 0; r < 2; ++r) {
      RobotIo& io = robots_[static_cast<std::size_t>(r)];
      io.name = sim::World::robotNames()[static_cast<std::size_t>(r)];
      ros::NodeHandle rnh(nh, io.name);
      io.image = image_transport::ImageTransport(rnh).advertise("camera/image_raw", 5);
      io.image_topic = io.image.getTopic();
      io.info = rnh.advertise<sensor_msgs::CameraInfo>("camera/camera_info", 5);
      io.joints = rnh.advertise<sensor_msgs::JointState>("joint_states", 10);
      io.leds = rnh.advertise<LedState>("leds", 10, true);
      rnh.setParam("robot_description", model_->xml());
      io.server = std::make_unique<ActionServer>(rnh, "execute_primitive",
                                                 boost::bind(&SimulatorNodelet::onGoal, this, r, boost::placeholders::_1),
                                                 boost::bind(&SimulatorNodelet::onCancel, this, r, boost::placeholders::_1), false);
      io.server->start();
      io.set_leds = rnh.advertiseService<SetLeds::Request, SetLeds::Response>(
          "set_leds", boost::bind(&SimulatorNodelet::onSetLeds, this, r, boost::placeholders::_1, boost::placeholders::_2));
    }
    // Rates are measured in simulated time (ros::Time under /clock): camera_rate frames per simulated second in any
    // pacing, lockstep included.
    camera_rate_ = c.camera_rate;
    for (int r = 0; r < 2; ++r) {
      camera_rates_[static_cast<std::size_t>(r)] = std::make_unique<diagnostic_updater::FrequencyStatus>(
          diagnostic_updater::FrequencyStatusParam(&camera_rate_, &camera_rate_, 0.1, 10), robots_[r].name + " camera");
      updater_->add(robots_[r].name + " camera", [this, r](diagnostic_updater::DiagnosticStatusWrapper& stat) {
        camera_rates_[static_cast<std::size_t>(r)]->run(stat);
        if (robots_[static_cast<std::size_t>(r)].image.getNumSubscribers() == 0 && !options_.render_unsubscribed)
          stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "not watched: not rendered");
      });
    }
    updater_->add("lockstep", this, &SimulatorNodelet::diagnoseLockstep);
    // What never moves goes to /tf_static once (latched; REP 105/120): world -> <robot>/odom (the start poses) and
    // every fixed joint of the description (base_footprint -> base_link -> torso, the camera, the legs).
    std::vector<geometry_msgs::TransformStamped> statics;
    const auto& links = model_->links();
    for (int r = 0; r < 2; ++r) {
      const std::string& robot = robots_[static_cast<std::size_t>(r)].name;
      geometry_msgs::TransformStamped t;
      t.header.stamp = ros::Time(world_->time());
      t.header.frame_id = "world";
      t.child_frame_id = robot + "/" + sim::PlanarBase::kOdom;
      t.transform = toTransform(world_->startPose(r));
      statics.push_back(t);
      for (const auto& link : links) {
        if (link.parent < 0 || link.joint >= 0 || link.planar_base) continue;
        t.header.frame_id = robot + "/" + links[static_cast<std::size_t>(link.parent)].name;
        t.child_frame_id = robot + "/" + link.name;
        t.transform = toTransform(sim::toEigen(link.segment.pose(0.0)));
        statics.push_back(t);
      }
    }
    static_tf_.sendTransform(statics);
    pending_pub_ = pnh.advertise<PendingDecisions>("pending_decisions", 1, true);
    decide_srv_ = pnh.advertiseService("decide", &SimulatorNodelet::onDecide, this);
    auto& barrier = common::DecisionBarrier::instance();
    // An observation (a perception's frame) is stamped with a frame the world may already be one frame past
    // (pipelined lockstep); its decision is due two frames after it, before the world can get there.
    barrier.configure(options_.hold_for_decisions ? 2.0 / c.camera_rate : 0.0);
    barrier.open("start", world_->time());   // the closed loop starts when its first node says so
    publishPending(barrier.pending());
    NODELET_INFO("Simulator: %s and %s %.2f m apart, physics %.0f Hz, cameras %dx%d at %.0f Hz, real-time factor %.2f%s",
                 robots_[0].name.c_str(), robots_[1].name.c_str(), c.distance, c.physics_rate, c.image_width,
                 c.image_height, c.camera_rate, options_.real_time_factor, options_.real_time_factor <= 0 ? " (as fast as possible)" : "");
    running_ = true;
    thread_ = std::thread(&SimulatorNodelet::loop, this);
  }

  void onGoal(int r, GoalHandle gh) {
    const auto goal = gh.getGoal();
    handleGoal(r, gh);
    // After the goal is scheduled or refused: the decisions it answers may let the clock on now.
    for (const auto& key : goal->answers) common::DecisionBarrier::instance().answer(key);
  }

  void handleGoal(int r, GoalHandle gh) {
    RobotIo& io = robots_[static_cast<std::size_t>(r)];
    const auto goal = gh.getGoal();
    std::string error;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      warnIfLate("goal '" + goal->name + "' for " + io.name, goal->start_at.toSec());
      // The primitives file is re-read when it changed, so edits apply without a restart; a malformed edit
      // refuses the goal with the parse error and the simulator carries on.
      const std::string file_error = primitives_->refresh();
      world_->setPrimitives(primitives_->library());
      if (!file_error.empty()) {
        error = file_error + "; goal refused until the file is fixed";
      } else if (io.goal) {
        error = "robot '" + io.name + "' is already executing '" + world_->status(r).primitive +
                "'; goals are not queued, send '" + goal->name + "' after that one ends";
      } else if (io.scheduled) {
        const auto& waiting = *io.scheduled->getGoal();
        error = "robot '" + io.name + "' has '" + waiting.name + "' scheduled at t=" +
                std::to_string(waiting.start_at.toSec()) + " s; goals are not queued, send '" + goal->name +
                "' after that one ends";
      } else if (!isDue(*goal)) {
        error = world_->checkPrimitive(r, goal->name);
        if (error.empty()) {
          gh.setAccepted("scheduled " + goal->name + " at t=" + std::to_string(goal->start_at.toSec()) + " s");
          io.scheduled = gh;
          return;
        }
      } else {
        error = startGoal(r, gh);
        if (error.empty()) {
          gh.setAccepted("executing " + goal->name);
          return;
        }
      }
    }
    NODELET_WARN_THROTTLE(1.0, "Simulator: %s: goal '%s' rejected: %s", io.name.c_str(), goal->name.c_str(), error.c_str());
    gh.setRejected(failure(error), error);
  }

  static ExecutePrimitiveResult failure(const std::string& message) {
    ExecutePrimitiveResult result;
    result.success = false;
    result.message = message;
    return result;
  }

  // A goal starts at the physics step nearest its start_at (at once when that is 0 or past). Mutex held.
  bool isDue(const ExecutePrimitiveGoal& goal) const {
    return goal.start_at.toSec() <= world_->time() + 0.5 * world_->dt();
  }

  // Starts the goal's primitive in the world and makes it robot r's running goal; returns "" or why not. Mutex held.
  std::string startGoal(int r, const GoalHandle& gh) {
    const auto goal = gh.getGoal();
    const std::string error = world_->startPrimitive(r, goal->name, goal->seed, goal->perturb);
    if (error.empty()) {
      RobotIo& io = robots_[static_cast<std::size_t>(r)];
      io.goal = gh;
      io.goal_execution = world_->status(r).execution_id;
    }
    return error;
  }

  void onCancel(int r, GoalHandle gh) {
    RobotIo& io = robots_[static_cast<std::size_t>(r)];
    std::lock_guard<std::mutex> lock(mutex_);
    if (io.scheduled && *io.scheduled == gh) {   // not started yet: nothing to stop in the world
      const std::string why = "canceled by the client before its start";
      gh.setCanceled(failure(why), why);
      io.scheduled.reset();
      return;
    }
    if (!io.goal || !(*io.goal == gh)) return;
    const std::string why = "canceled by the client";
    world_->cancelPrimitive(r, why);
    gh.setCanceled(failure(why), why);
    io.goal.reset();
  }

  bool onSetLeds(int r, SetLeds::Request& req, SetLeds::Response& res) {
    sim::LedColour colour;
    if (!fromMsg(req.colour, colour)) {
      res.success = false;
      res.message = "unknown colour " + std::to_string(req.colour) + " (OFF=0, RED=1, GREEN=2, BLUE=3, WHITE=4)";
      return true;
    }
    if (req.duration.toSec() < 0) {
      res.success = false;
      res.message = "negative duration";
      return true;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    RobotIo& io = robots_[static_cast<std::size_t>(r)];
    warnIfLate("set_leds for " + io.name, req.start_at.toSec());
    const RobotIo::LedChange change{colour, req.duration.toSec(), req.start_at.toSec()};
    if (change.start_at <= world_->time() + 0.5 * world_->dt()) {
      world_->setLeds(r, colour, change.duration);
      io.scheduled_leds.reset();
    } else {
      io.scheduled_leds = change;   // a later request replaces it: the LEDs show one colour at a time
    }
    res.success = true;
    return true;
  }

  // A command for a time already past, with the barrier on: its sender did not hold a decision open until it was
  // sent (or answered it too early), so it takes effect late, at a time that depends on the machine's load.
  void warnIfLate(const std::string& what, double start_at) const {
    if (start_at <= 0 || !common::DecisionBarrier::instance().enabled()) return;
    if (start_at < world_->time() - 0.5 * world_->dt())
      NODELET_WARN("Simulator: %s at t=%.4f s arrived at t=%.4f s, late: this run is not repeatable (a decision was "
                   "answered before its command was sent, or none was pending)", what.c_str(), start_at,
                   world_->time());
  }

  bool onDecide(Decide::Request& req, Decide::Response& res) {
    auto& barrier = common::DecisionBarrier::instance();
    std::string problems;
    for (const auto& key : req.answered)
      if (!barrier.answer(key) && barrier.enabled()) problems += "'" + key + "' was not pending; ";
    if (req.due.size() != req.opened.size()) {
      res.success = false;
      res.message = problems + "opened and due differ in length (" + std::to_string(req.opened.size()) + " vs " +
                    std::to_string(req.due.size()) + "); nothing opened";
      return true;
    }
    double now = 0;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      now = world_->time();
    }
    for (std::size_t i = 0; i < req.opened.size(); ++i) {
      if (req.due[i].toSec() < now)
        problems += "'" + req.opened[i] + "' is due at t=" + std::to_string(req.due[i].toSec()) +
                    " s, already past (t=" + std::to_string(now) + " s); ";
      barrier.open(req.opened[i], req.due[i].toSec());
    }
    if (problems.find("already past") != std::string::npos)
      NODELET_WARN("Simulator: decide: %s: this run is not repeatable", problems.c_str());
    res.success = problems.empty();
    res.message = problems;
    return true;
  }

  static bool onlyStart(const std::vector<common::PendingDecision>& due) {
    return due.size() == 1 && due.front().key == "start";
  }

  void publishPending(const std::vector<common::PendingDecision>& due) {
    PendingDecisions msg;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      msg.header.stamp = ros::Time(world_->time());
    }
    for (const auto& d : due) {
      msg.keys.push_back(d.key);
      msg.due.push_back(ros::Time(d.due));
    }
    pending_pub_.publish(msg);
  }

  // Before a step: waits while a decision due at or before that step is pending (the step nearest its due time
  // may be taken only once it is answered, so commands for that time are in). A decision still pending after
  // decision_timeout_s is dropped: its node died or hangs, and the run goes on, no longer repeatable.
  void holdForDecisions() {
    auto& barrier = common::DecisionBarrier::instance();
    if (!barrier.enabled()) return;
    double before = 0;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      before = world_->time() + 1.5 * world_->dt();
    }
    bool waited = false;
    bool clear = barrier.wait(before, options_.decision_timeout_s, [this] { return !running_ || !ros::ok(); },
                                    [&](const std::vector<common::PendingDecision>& due) {
                                      waited = true;
                                      publishPending(due);
                                      rosgraph_msgs::Clock clock;   // the clock stands, and says where
                                      clock.clock = ros::Time(before - 1.5 * world_->dt());
                                      clock_pub_.publish(clock);
                                    });
    // The start waits for as long as the first node takes to come up (as start_when_watched does); any other
    // decision for decision_timeout_s.
    while (!clear && running_ && ros::ok() && onlyStart(barrier.dueBefore(before)))
      clear = barrier.wait(before, options_.decision_timeout_s, [this] { return !running_ || !ros::ok(); },
                           [&](const std::vector<common::PendingDecision>& due) { publishPending(due); });
    if (!clear && running_ && ros::ok()) {
      std::string keys;
      for (const auto& d : barrier.drop(before)) keys += " " + d.key;
      NODELET_WARN("Simulator: no answer to the pending decision(s)%s after %.0f s (wall, decision_timeout_s): "
                   "dropped; this run is no longer repeatable", keys.c_str(), options_.decision_timeout_s);
    }
    if (waited) publishPending({});
  }

  void loop() {
    using Clock = std::chrono::steady_clock;
    // Until both cameras are watched, time does not move: at real_time_factor 0 nothing is rendered for nobody, and
    // the simulated seconds that would pass while the other nodes start up (a wall-clock duration) would shift the
    // whole run's timeline from one start to the next.
    while (options_.start_when_watched && running_ && ros::ok() &&
           (robots_[0].image.getNumSubscribers() == 0 || robots_[1].image.getNumSubscribers() == 0)) {
      rosgraph_msgs::Clock clock;
      clock.clock = ros::Time(world_->time());
      clock_pub_.publish(clock);
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    const auto wall0 = Clock::now();
    const double sim0 = world_->time();
    std::vector<std::pair<GoalHandle, ExecutePrimitiveResult>> finished;
    while (running_ && ros::ok()) {
      finished.clear();
      std::vector<sim::PrimitiveEventData> events;
      bool frame = false;
      double now = 0;
      holdForDecisions();
      if (!running_ || !ros::ok()) break;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        world_->step();
        now = world_->time();
        startScheduled(finished);
        events = world_->takeEvents();
        for (const auto& e : events) {
          if (e.started) continue;
          RobotIo& io = robots_[static_cast<std::size_t>(world_->robotIndex(e.robot))];
          if (!io.goal || io.goal_execution != e.execution_id) continue;
          ExecutePrimitiveResult result;
          const sim::ExecutionStatus& st = world_->status(world_->robotIndex(e.robot));
          result.success = e.success;
          result.message = e.message;
          result.start = ros::Time(st.start);
          result.end = ros::Time(st.end);
          result.duration = result.end - result.start;
          // Opened before the step ends, so the world does not step on before the client has the result.
          const std::string& key = io.goal->getGoal()->result_decision;
          if (!key.empty()) common::DecisionBarrier::instance().open(key, now);
          finished.emplace_back(*io.goal, result);
          io.goal.reset();
        }
        frame = world_->cameraDue();
        if (frame) renderFrame(now);
      }
      // Lockstep: a frame is published only once every in-process consumer of the previous one (the perception
      // nodelets) is done with it, so a loaded machine slows the simulation instead of dropping frames. Pipelined,
      // the world steps and renders frame k+1 while the consumers work on frame k (a camera's one frame of
      // latency), which keeps both cores busy; unpipelined, the world also waits for frame k before it moves on.
      if (frame) {
        if (options_.wait_for_consumers) waitForConsumers();
        publishImages();
        if (options_.wait_for_consumers && !options_.pipelined) waitForConsumers();
      }
      rosgraph_msgs::Clock clock;
      clock.clock = ros::Time(now);
      clock_pub_.publish(clock);
      {
        std::lock_guard<std::mutex> lock(diagnostics_mutex_);
        sim_time_ = now;
        if (frame) ++frames_published_;
      }
      for (const auto& e : events) events_pub_.publish(toMsg(e));
      for (auto& f : finished) {
        if (f.second.success) f.first.setSucceeded(f.second, f.second.message);
        else f.first.setAborted(f.second, f.second.message);
      }
      if (options_.real_time_factor > 0) {
        const double wall_due = (now - sim0) / options_.real_time_factor;
        std::this_thread::sleep_until(wall0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(wall_due)));
      }
    }
  }

  // Called with the mutex held after each step: starts the scheduled goals whose time has come (the step nearest
  // start_at); a start the world refuses then (an unreachable waypoint) aborts its goal with the reason.
  void startScheduled(std::vector<std::pair<GoalHandle, ExecutePrimitiveResult>>& finished) {
    for (int r = 0; r < 2; ++r) {
      RobotIo& io = robots_[static_cast<std::size_t>(r)];
      if (io.scheduled_leds && io.scheduled_leds->start_at <= world_->time() + 0.5 * world_->dt()) {
        world_->setLeds(r, io.scheduled_leds->colour, io.scheduled_leds->duration);
        io.scheduled_leds.reset();
      }
      if (!io.scheduled || !isDue(*io.scheduled->getGoal())) continue;
      const GoalHandle gh = *io.scheduled;
      io.scheduled.reset();
      const std::string error = startGoal(r, gh);
      if (!error.empty()) finished.emplace_back(gh, failure(error));
    }
  }

  // Waits (bounded by consumer_timeout: a stuck consumer is reported, not waited for forever) until the images
  // published last are processed. Not under the mutex: goals and LED requests go on meanwhile.
  void waitForConsumers() {
    for (RobotIo& io : robots_) {
      if (io.published_seq == 0) continue;
      using Clock = std::chrono::steady_clock;
      const auto t0 = Clock::now();
      const bool done =
          common::ImageProvenance::instance().waitProcessed(io.image_topic, io.published_seq, options_.consumer_timeout);
      {
        std::lock_guard<std::mutex> lock(diagnostics_mutex_);
        ++waits_;
        wait_s_ += std::chrono::duration<double>(Clock::now() - t0).count();
        if (!done) ++wait_timeouts_, last_timeout_ = io.image_topic + " frame " + std::to_string(io.published_seq);
      }
      if (!done)
        NODELET_WARN_THROTTLE(5.0, "Simulator: a consumer of %s took over %.1f s for frame %u; moving on",
                              io.image_topic.c_str(), options_.consumer_timeout, io.published_seq);
      io.published_seq = 0;
    }
  }

  void diagnoseSimulator(diagnostic_updater::DiagnosticStatusWrapper& stat) {
    std::lock_guard<std::mutex> lock(diagnostics_mutex_);
    if (!start_error_.empty()) return stat.summary(diagnostic_msgs::DiagnosticStatus::ERROR, start_error_);
    stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "running");
    stat.add("simulated time (s)", sim_time_);
    stat.add("camera frames", frames_published_);
  }

  // WARN while waits hit consumer_timeout (a consumer too slow or stuck: frames go out before it is done).
  void diagnoseLockstep(diagnostic_updater::DiagnosticStatusWrapper& stat) {
    std::lock_guard<std::mutex> lock(diagnostics_mutex_);
    if (!options_.wait_for_consumers) {
      stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "off (wait_for_consumers false)");
    } else if (wait_timeouts_ > reported_timeouts_) {
      stat.summaryf(diagnostic_msgs::DiagnosticStatus::WARN, "%llu wait(s) for the consumers hit consumer_timeout "
                    "(%.1f s) since the last report", static_cast<unsigned long long>(wait_timeouts_ - reported_timeouts_),
                    options_.consumer_timeout);
    } else {
      stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "consumers keep up");
    }
    reported_timeouts_ = wait_timeouts_;
    stat.add("waits", waits_);
    stat.add("mean wait (ms, wall)", waits_ ? 1000.0 * wait_s_ / static_cast<double>(waits_) : 0.0);
    stat.add("waits that hit consumer_timeout", wait_timeouts_);
    stat.add("last timed-out frame", last_timeout_);
    stat.add("consumer_timeout (s)", options_.consumer_timeout);
  }

  // Publishes the images renderFrame made; only the loop thread touches them.
  void publishImages() {
    for (RobotIo& io : robots_) {
      if (!io.rendered) continue;
      common::ImageProvenance::instance().registerPublished(io.image_topic, io.rendered->header.seq, io.rendered.get(),
                                                            io.rendered->data.data());
      io.image.publish(io.rendered);   // never touched again
      camera_rates_[static_cast<std::size_t>(&io - robots_.data())]->tick();
      io.published_seq = io.rendered->header.seq;
      io.info.publish(io.rendered_info);
      io.rendered.reset();
      io.rendered_info.reset();
    }
  }

  // Called with the mutex held, once per camera frame: renders both cameras (published by publishImages) and
  // publishes the robots' state of the same instant.
  void renderFrame(double now) {
    const ros::Time stamp(now);
    ++frames_;
    const auto& links = model_->links();
    std::vector<geometry_msgs::TransformStamped> tfs;
    visualization_msgs::MarkerArray markers;
    std::array<std::uint8_t*, 2> pixels{nullptr, nullptr};
    for (int r = 0; r < 2; ++r) {
      RobotIo& io = robots_[static_cast<std::size_t>(r)];
      if (!options_.render_unsubscribed && io.image.getNumSubscribers() == 0 && io.info.getNumSubscribers() == 0) continue;
      const sim::PinholeCamera cam = world_->camera(r);
      auto image = boost::make_shared<sensor_msgs::Image>();
      image->header.stamp = stamp;
      image->header.frame_id = io.name + "/CameraTop_optical_frame";
      image->header.seq = ++io.seq;
      image->width = static_cast<std::uint32_t>(cam.width);
      image->height = static_cast<std::uint32_t>(cam.height);
      image->encoding = sensor_msgs::image_encodings::RGB8;
      image->step = static_cast<std::uint32_t>(cam.width * 3);
      image->data.resize(static_cast<std::size_t>(image->step) * cam.height);
      pixels[static_cast<std::size_t>(r)] = image->data.data();
      io.rendered_info = toCameraInfo(cam, image->header);
      io.rendered = image;
    }
    world_->renderCameras(pixels);   // straight into the messages (no copy), both cameras at once
    for (int r = 0; r < 2; ++r) {
      RobotIo& io = robots_[static_cast<std::size_t>(r)];
      // joint states and tf of the moving joints (frames "<robot>/<link>"; the fixed ones are on /tf_static), and
      // the planar base as one transform odom -> base_footprint, as a robot's odometry publishes it
      const auto& q = world_->jointPositions(r);
      std::vector<double> positions;
      for (std::size_t j : joint_indices_) positions.push_back(q[j]);
      io.joints.publish(toJointState(joint_names_, positions, stamp));
      geometry_msgs::TransformStamped t;
      t.header.stamp = stamp;
      t.header.frame_id = io.name + "/" + sim::PlanarBase::kOdom;
      t.child_frame_id = io.name + "/" + sim::PlanarBase::kFootprint;
      t.transform = toTransform(model_->linkPose(q, model_->footprintLink()));
      tfs.push_back(t);
      for (std::size_t l = 0; l < links.size(); ++l) {
        if (links[l].parent < 0 || links[l].joint < 0 || links[l].planar_base) continue;
        t.header.frame_id = io.name + "/" + links[static_cast<std::size_t>(links[l].parent)].name;
        t.child_frame_id = io.name + "/" + links[l].name;
        t.transform = toTransform(sim::toEigen(links[l].segment.pose(q[static_cast<std::size_t>(links[l].joint)])));
        tfs.push_back(t);
      }
      const sim::LedColour led = world_->leds(r);
      if (static_cast<int>(led) != io.last_led || frames_ % 30 == 0) {   // on change, and once a second
        io.leds.publish(toLedMsg(io.name, led, world_->ledsUntil(r), now));
        io.last_led = static_cast<int>(led);
      }
      markers.markers.push_back(toLedMarker(led, io.name + "/Head", r, stamp));
      if (io.goal) {
        ExecutePrimitiveFeedback fb;
        fb.progress = static_cast<float>(world_->status(r).progress);
        fb.waypoint = static_cast<std::uint32_t>(world_->status(r).waypoint);
        io.goal->publishFeedback(fb);
      }
    }
    tf_.sendTransform(tfs);
    markers_pub_.publish(markers);
  }

  std::unique_ptr<sim::RobotModel> model_;
  std::unique_ptr<sim::PrimitiveFile> primitives_;
  std::unique_ptr<sim::World> world_;
  std::vector<RobotIo> robots_;
  std::vector<std::string> joint_names_;  // the robot's joints (not the planar base), in the model's order
  std::vector<std::size_t> joint_indices_;   // their indices in World::jointPositions
  std::mutex mutex_;
  std::thread thread_;
  std::atomic<bool> running_{false};
  sim::SimNodeletOptions options_;  // pacing and lockstep (sim/config.h, declared in simSettings())
  std::uint64_t frames_ = 0;
  ros::Publisher clock_pub_, events_pub_, markers_pub_, pending_pub_;
  ros::ServiceServer decide_srv_;
  tf2_ros::TransformBroadcaster tf_;
  tf2_ros::StaticTransformBroadcaster static_tf_;
  // Diagnostics: written by the loop, read by the updater's timer under diagnostics_mutex_.
  std::mutex diagnostics_mutex_;
  std::string start_error_, last_timeout_;
  double sim_time_ = 0, wait_s_ = 0, camera_rate_ = 0;
  std::uint64_t frames_published_ = 0, waits_ = 0, wait_timeouts_ = 0, reported_timeouts_ = 0;
  std::array<std::unique_ptr<diagnostic_updater::FrequencyStatus>, 2> camera_rates_;
  std::unique_ptr<diagnostic_updater::Updater> updater_;
  ros::WallTimer diagnostics_timer_;
};

}  // namespace gesture_learning

PLUGINLIB_EXPORT_CLASS(gesture_learning::SimulatorNodelet, nodelet::Nodelet)
