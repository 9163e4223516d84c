// Perception: the thin ROS door of the vision core (src/vision). Subscribes to any sensor_msgs/Image topic
// (`image`), views it with cv_bridge::toCvShare (no copy for rgb8/bgr8/mono8/rgba8/bgra8), calls
// vision::Perception::process() and publishes the feature graph (`features`), gesture segments (`segment`), the
// feedback light (`feedback_light`), CopyStats (`copy_stats`, the zero-copy proof) and, only while someone
// subscribes, the debug image (`debug_image`). Oracle segmentation listens to `primitive_events`.
// Parameters: every key of config/perception.yaml as a private parameter (vision::perceptionSettings); an unknown
// key, a value of another type or out of range is logged and perception does not start. Bad frames are logged
// (throttled) and skipped; the nodelet never dies.
// Diagnostics (/diagnostics, diagnostic_updater, once a wall second): "<name>: perception" (ERROR when off, WARN on
// the detector fallback; frame, rejection and segment counts) and "<name>: perception rate" (processed frames).
// Live tuning: dynamic_reconfigure server ~tuning (PerceptionTuning.cfg, generated from the live settings of
// vision::perceptionSettings); a change is applied between two frames through Perception::retune.
#include "gesture_learning/CopyStats.h"
#include "gesture_learning/PrimitiveEvent.h"
#include "gesture_learning/common/copy_auditor.h"
#include "gesture_learning/common/decision_barrier.h"
#include "gesture_learning/ros/msg_conversion.h"
#include "gesture_learning/PerceptionTuningConfig.h"
#include "gesture_learning/ros/settings_params.h"
#include "gesture_learning/ros/tuning.h"
#include "gesture_learning/vision/perception.h"

#include <cv_bridge/cv_bridge.h>
#include <diagnostic_updater/diagnostic_updater.h>
#include <diagnostic_updater/update_functions.h>
#include <dynamic_reconfigure/server.h>
#include <image_transport/image_transport.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/image_encodings.h>

#include <atomic>
#include <limits>
#include <memory>
#include <mutex>
#include <pluginlib/class_list_macros.hpp>

namespace gesture_learning {

namespace enc = sensor_msgs::image_encodings;

class PerceptionNodelet : public nodelet::Nodelet {
 public:
  ~PerceptionNodelet() override {
    if (!lockstep_topic_.empty()) common::ImageProvenance::instance().unregisterConsumer(lockstep_topic_);
  }

 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    // Diagnostics first: a perception that is off says why on /diagnostics too.
    updater_ = std::make_unique<diagnostic_updater::Updater>(nh, pnh, getName());
    updater_->setHardwareID(nh.resolveName("image"));
    updater_->add("perception", this, &PerceptionNodelet::diagnose);
    updater_->add(rate_);
    diagnostics_timer_ = nh.createWallTimer(ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) {
      updater_->force_update();  // wall time: a stalled sim clock must not silence the diagnostics
    });
    vision::PerceptionOptions options;
    const std::string problem = nodeletSettingsProblem<vision::PerceptionOptions>(
        pnh, options, vision::perceptionSettings, [](const auto& o, const std::string&) { vision::validate(o); });
    if (!problem.empty()) {
      NODELET_ERROR("Perception: bad settings, perception is off: %s", problem.c_str());
      setStatus(diagnostic_msgs::DiagnosticStatus::ERROR, "bad settings, perception is off: " + problem);
      return;
    }
    try {
      auto made = std::make_unique<vision::Perception>(options);
      std::lock_guard<std::mutex> lock(mutex_);  // the diagnostics timer reads it
      perception_ = std::move(made);
    } catch (const std::exception& e) {
      // A missing or broken detector file must not take the manager down: fall back to the stock face cascade,
      // which finds nothing on robots, so the failure is visible (subject_found = false) and logged.
      NODELET_ERROR("Perception: %s; falling back to detector/type haar with the stock face cascade", e.what());
      setStatus(diagnostic_msgs::DiagnosticStatus::WARN,
                std::string(e.what()) + "; fell back to detector/type haar with the stock face cascade");
      options.detector.type = "haar";
      options.detector.face_cascade = vision::DetectorOptions{}.face_cascade;
      options.detector.upper_body_cascade.clear();
      try {
        auto made = std::make_unique<vision::Perception>(options);
        std::lock_guard<std::mutex> lock(mutex_);  // the diagnostics timer reads it
        perception_ = std::move(made);
      } catch (const std::exception& e2) {
        NODELET_ERROR("Perception: no usable detector either (%s); perception is off", e2.what());
        setStatus(diagnostic_msgs::DiagnosticStatus::ERROR,
                  std::string("no usable detector (") + e2.what() + "); perception is off");
        return;
      }
    }
    features_pub_ = nh.advertise<FeatureGraph>("features", 10);
    segment_pub_ = nh.advertise<GestureSegment>("segment", 10);
    light_pub_ = nh.advertise<FeedbackLight>("feedback_light", 10);
    stats_pub_ = nh.advertise<CopyStats>("copy_stats", 10);
    debug_pub_ = nh.advertise<sensor_msgs::Image>("debug_image", 2);
    // Oracle segmentation reads the ground truth; own_robot reads only its own robot's events (its own motion).
    if (options.segmenter.mode == "oracle" || !options.motion.own_robot.empty())
      events_sub_ = nh.subscribe("primitive_events", 50, &PerceptionNodelet::onEvent, this);
    // Everything onImage uses exists before the image subscription does: a simulator in the same manager
    // publishes from its first step, and a frame can arrive before subscribe() returns.
    const std::string image_topic = nh.resolveName("image");
    auditor_ = std::make_unique<common::CopyAuditor>(image_topic);
    // Lockstep: a simulator in this process waits until this nodelet is done with each frame.
    common::ImageProvenance::instance().registerConsumer(image_topic);
    lockstep_topic_ = image_topic;
    // image_transport, raw transport: an image from the same manager arrives as the publisher's own shared_ptr,
    // without a copy. (Not read from ~image_transport: the private namespace holds only declared settings.)
    image_sub_ = image_transport::ImageTransport(nh).subscribe("image", 2, &PerceptionNodelet::onImage, this,
                                                               image_transport::TransportHints("raw"));
    startTuning(pnh);
    NODELET_INFO("Perception: %s -> %s, detector %s, segmentation %s", image_sub_.getTopic().c_str(),
                 features_pub_.getTopic().c_str(), options.detector.type.c_str(), options.segmenter.mode.c_str());
  }

  // The dynamic_reconfigure server starts from the values in force (the config file and parameters), not from the
  // generated defaults, and only then takes changes.
  void startTuning(const ros::NodeHandle& pnh) {
    tuning_ = std::make_unique<dynamic_reconfigure::Server<PerceptionTuningConfig>>(tuning_mutex_,
                                                                                    ros::NodeHandle(pnh, kTuningNamespace));
    std::vector<std::string> names;
    for (const auto& d : PerceptionTuningConfig::__getParamDescriptions__()) names.push_back(d->name);
    PerceptionTuningConfig now;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      vision::PerceptionOptions current = perception_->options();
      const common::SettingGroup group = vision::perceptionSettings(current);
      const std::string mismatch = tuningMismatch(group, names);
      if (!mismatch.empty()) NODELET_ERROR("Perception: %s", mismatch.c_str());
      dynamic_reconfigure::Config msg = tuningMessage(group);
      now.__fromMessage__(msg);
    }
    tuning_->updateConfig(now);
    tuning_->setCallback(boost::bind(&PerceptionNodelet::onTuning, this, boost::placeholders::_1,
                                     boost::placeholders::_2));
  }

  // A change from dynamic_reconfigure (already clamped to the declared ranges): set through the settings group,
  // applied between two frames (under the frame mutex); a refused one is logged. Answers with what is in force.
  void onTuning(PerceptionTuningConfig& config, std::uint32_t) {
    dynamic_reconfigure::Config msg;
    config.__toMessage__(msg);
    std::lock_guard<std::mutex> lock(mutex_);
    vision::PerceptionOptions next = perception_->options();
    try {
      common::SettingGroup group = vision::perceptionSettings(next);
      applyTuningMessage(msg, group, "dynamic_reconfigure of " + getPrivateNodeHandle().getNamespace());
      const std::string changed = changes(perception_->options(), next);
      perception_->retune(next);
      if (!changed.empty()) {
        ++tunings_;
        NODELET_INFO("Perception: retuned %s", changed.c_str());
      }
    } catch (const std::exception& e) {
      NODELET_ERROR("Perception: tuning refused: %s", e.what());
      std::lock_guard<std::mutex> status_lock(status_mutex_);
      last_tuning_error_ = e.what();
    }
    vision::PerceptionOptions in_force = perception_->options();
    dynamic_reconfigure::Config answer = tuningMessage(vision::perceptionSettings(in_force));
    config.__fromMessage__(answer);
  }

  // "key old -> new, ..." of the live settings that differ ("" for a repeat of the values in force).
  static std::string changes(vision::PerceptionOptions before, vision::PerceptionOptions after) {
    std::string out;
    const common::SettingGroup a = vision::perceptionSettings(before), b = vision::perceptionSettings(after);
    for (std::size_t i = 0; i < a.entries().size(); ++i) {
      const auto &x = a.entries()[i], &y = b.entries()[i];
      if (x.live && x.value_text != y.value_text)
        out += (out.empty() ? "" : ", ") + x.info.key + " " + x.value_text + " -> " + y.value_text;
    }
    return out;
  }

  void setStatus(unsigned char level, const std::string& message) {
    std::lock_guard<std::mutex> lock(status_mutex_);
    status_level_ = level;
    status_message_ = message;
  }

  // "perception": what the nodelet's own counters say; the rate is the FrequencyStatus.
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
    std::lock_guard<std::mutex> frame_lock(mutex_);  // (always before status_mutex_)
    if (perception_) {  // the live settings in force: what a tuning did
      vision::PerceptionOptions in_force = perception_->options();
      const common::SettingGroup group = vision::perceptionSettings(in_force);
      for (const auto& e : group.entries())
        if (e.live) stat.add(e.info.key, e.value_text);
    }
    std::lock_guard<std::mutex> lock(status_mutex_);
    stat.summary(status_level_, status_message_);
    stat.add("frames processed", frames_.load());
    stat.add("frames rejected", rejected_.load());
    stat.add("last rejection", last_rejection_);
    stat.add("segments started", segments_.load());
    stat.add("live changes applied", tunings_.load());
    stat.add("last refused change", last_tuning_error_);
  }

  void rejected(const std::string& why) {
    ++rejected_;
    std::lock_guard<std::mutex> lock(status_mutex_);
    last_rejection_ = why;
  }

  void onEvent(const PrimitiveEventConstPtr& e) {
    std::lock_guard<std::mutex> lock(mutex_);
    perception_->addPrimitiveEvent(e->robot, e->primitive, e->phase == PrimitiveEvent::STARTED, e->header.stamp.toSec());
  }


  // Marks a frame done however onImage returns, so a waiting producer is released even on a bad frame.
  struct FrameDone {
    const std::string& topic;
    std::uint32_t seq;
    ~FrameDone() { common::ImageProvenance::instance().markProcessed(topic, seq); }
  };

  void onImage(const sensor_msgs::ImageConstPtr& image) {
    const FrameDone done{lockstep_topic_, image->header.seq};
    ImageView view;
    try {
      view = viewImage(image);
    } catch (const cv_bridge::Exception& ex) {
      NODELET_ERROR_THROTTLE(5.0, "Perception: cannot use image on %s (encoding '%s', %ux%u): %s",
                             image_sub_.getTopic().c_str(), image->encoding.c_str(), image->width, image->height,
                             ex.what());
      rejected("encoding '" + image->encoding + "': " + ex.what());
      return;
    }
    auditor_->audit(image->header.seq, image.get(), view.image->image.data);
    stats_pub_.publish(toMsg(auditor_->counts(), auditor_->topic(), image->header.stamp));

    vision::PerceptionResult r;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      try {
        r = perception_->process(view.image->image, view.rgb, image->header.stamp.toSec(), image->header.seq);
      } catch (const std::exception& ex) {
        NODELET_ERROR_THROTTLE(5.0, "Perception: frame %u on %s failed: %s", image->header.seq,
                               image_sub_.getTopic().c_str(), ex.what());
        rejected(ex.what());
        return;
      }
    }
    if (!r.ok) {
      NODELET_ERROR_THROTTLE(5.0, "Perception: rejected frame %u on %s (%s, %ux%u): %s", image->header.seq,
                             image_sub_.getTopic().c_str(), image->encoding.c_str(), image->width, image->height,
                             r.error.c_str());
      rejected(r.error);
      return;
    }
    ++frames_;
    rate_.tick();
    for (const auto& e : r.segments)
      if (e.phase == vision::SegmentEvent::Phase::Started) ++segments_;
    features_pub_.publish(toMsg(r.graph, image->header));
    for (const auto& e : r.segments) {
      // A finished segment will be classified, and its viewer owes a decision on it: opened here, inside the
      // lockstep (before this frame is marked done), so the simulator cannot step past it before the answer comes.
      if (e.phase == vision::SegmentEvent::Phase::Ended)
        common::DecisionBarrier::instance().observe(common::DecisionBarrier::segmentKey(image->header.frame_id, e.id),
                                                    e.stamp);
      segment_pub_.publish(toMsg(e, image->header));
    }
    light_pub_.publish(toMsg(r.light, image->header));
    if (debug_pub_.getNumSubscribers() > 0) {  // drawing costs time: only for someone who looks
      auto debug = cv_bridge::CvImage(image->header, enc::BGR8, vision::drawDebug(r)).toImageMsg();
      debug_pub_.publish(debug);
    }
  }

  std::mutex mutex_;  // the frame: process(), primitive events and retune() never overlap
  std::unique_ptr<vision::Perception> perception_;
  boost::recursive_mutex tuning_mutex_;
  std::unique_ptr<dynamic_reconfigure::Server<PerceptionTuningConfig>> tuning_;
  // Diagnostics: counters written per frame, read by the updater's timer.
  double min_rate_ = 0, max_rate_ = std::numeric_limits<double>::infinity();  // no declared rate: report it
  diagnostic_updater::FrequencyStatus rate_{diagnostic_updater::FrequencyStatusParam(&min_rate_, &max_rate_, 0.1, 10),
                                            "perception rate"};
  std::unique_ptr<diagnostic_updater::Updater> updater_;
  ros::WallTimer diagnostics_timer_;
  std::mutex status_mutex_;
  unsigned char status_level_ = diagnostic_msgs::DiagnosticStatus::OK;
  std::string status_message_ = "running", last_rejection_, last_tuning_error_;
  std::atomic<std::uint64_t> frames_{0}, rejected_{0}, segments_{0}, tunings_{0};
  std::unique_ptr<common::CopyAuditor> auditor_;
  std::string lockstep_topic_;
  image_transport::Subscriber image_sub_;
  ros::Subscriber events_sub_;
  ros::Publisher features_pub_, segment_pub_, light_pub_, stats_pub_, debug_pub_;
};

}  // namespace gesture_learning

PLUGINLIB_EXPORT_CLASS(gesture_learning::PerceptionNodelet, nodelet::Nodelet)
