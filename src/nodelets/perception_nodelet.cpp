// Perception: the thin ROS door of the vision core (src/vision). Subscribes to any sensor_msgs/Image topic
// (`image`), views it with cv_bridge::toCvShare (no copy for rgb8/bgr8/mono8/rgba8/bgra8), calls
// vision::Perception::process() and publishes the feature graph (`features`), gesture segments (`segment`), the
// feedback light (`feedback_light`), CopyStats (`copy_stats`, the zero-copy proof) and, only while someone
// subscribes, the debug image (`debug_image`). Oracle segmentation listens to `primitive_events`.
// Parameters: every key of config/perception.yaml as a private parameter (vision::perceptionSettings); an unknown
// key, a value of another type or out of range is logged and perception does not start. Bad frames are logged
// (throttled) and skipped; the nodelet never dies.
#include "gesture_learning/CopyStats.h"
#include "gesture_learning/PrimitiveEvent.h"
#include "gesture_learning/common/copy_auditor.h"
#include "gesture_learning/common/decision_barrier.h"
#include "gesture_learning/ros/msg_conversion.h"
#include "gesture_learning/ros/settings_params.h"
#include "gesture_learning/vision/perception.h"

#include <cv_bridge/cv_bridge.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/image_encodings.h>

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
    vision::PerceptionOptions options;
    const std::string problem = nodeletSettingsProblem<vision::PerceptionOptions>(
        pnh, options, vision::perceptionSettings, [](const auto& o, const std::string&) { vision::validate(o); });
    if (!problem.empty()) {
      NODELET_ERROR("Perception: bad settings, perception is off: %s", problem.c_str());
      return;
    }
    try {
      perception_ = std::make_unique<vision::Perception>(options);
    } catch (const std::exception& e) {
      // A missing or broken detector file must not take the manager down: fall back to the stock face cascade,
      // which finds nothing on robots, so the failure is visible (subject_found = false) and logged.
      NODELET_ERROR("Perception: %s; falling back to detector/type haar with the stock face cascade", e.what());
      options.detector.type = "haar";
      options.detector.face_cascade = vision::DetectorOptions{}.face_cascade;
      options.detector.upper_body_cascade.clear();
      try {
        perception_ = std::make_unique<vision::Perception>(options);
      } catch (const std::exception& e2) {
        NODELET_ERROR("Perception: no usable detector either (%s); perception is off", e2.what());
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
    image_sub_ = nh.subscribe("image", 2, &PerceptionNodelet::onImage, this);
    NODELET_INFO("Perception: %s -> %s, detector %s, segmentation %s", image_sub_.getTopic().c_str(),
                 features_pub_.getTopic().c_str(), options.detector.type.c_str(), options.segmenter.mode.c_str());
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
        return;
      }
    }
    if (!r.ok) {
      NODELET_ERROR_THROTTLE(5.0, "Perception: rejected frame %u on %s (%s, %ux%u): %s", image->header.seq,
                             image_sub_.getTopic().c_str(), image->encoding.c_str(), image->width, image->height,
                             r.error.c_str());
      return;
    }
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

  std::mutex mutex_;
  std::unique_ptr<vision::Perception> perception_;
  std::unique_ptr<common::CopyAuditor> auditor_;
  std::string lockstep_topic_;
  ros::Subscriber image_sub_, events_sub_;
  ros::Publisher features_pub_, segment_pub_, light_pub_, stats_pub_, debug_pub_;
};

}  // namespace gesture_learning

PLUGINLIB_EXPORT_CLASS(gesture_learning::PerceptionNodelet, nodelet::Nodelet)
