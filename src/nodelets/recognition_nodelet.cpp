// Recognition: buffers a robot's feature graphs and classifies every finished gesture segment
// (string of feature graphs -> affinity matrix -> detector bank -> classifier, src/recognition).
// Subscribes  features (FeatureGraph), segment (GestureSegment; ENDED ones are classified)
// Publishes   gesture (GestureClassification), gesture_marker (visualization_msgs/Marker, text above the
//             observed robot), affinity_image (mono8 N x N affinity matrix; computed only while subscribed)
// Parameters  config/recognition.yaml, loaded into the private namespace (rec::recognitionSettings: affinity/*,
//             min_frames, dtw/*, nodelet/*).
// With bad settings or without a usable model it keeps running and answers every segment with valid = false and
// the reason.
// Diagnostics (/diagnostics, once a wall second): "<name>: model" is ERROR with that reason (the file and field at
// fault), OK with the model's files and classes; counts of classified and unclassifiable segments.
#include "gesture_learning/FeatureGraph.h"
#include "gesture_learning/GestureClassification.h"
#include "gesture_learning/GestureSegment.h"
#include "gesture_learning/recognition/config.h"
#include "gesture_learning/recognition/model.h"
#include "gesture_learning/recognition/segment_buffer.h"
#include "gesture_learning/ros/msg_conversion.h"
#include "gesture_learning/ros/settings_params.h"

#include <cv_bridge/cv_bridge.h>
#include <diagnostic_updater/diagnostic_updater.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/image_encodings.h>
#include <visualization_msgs/Marker.h>

#include <deque>
#include <iomanip>
#include <memory>
#include <mutex>
#include <pluginlib/class_list_macros.hpp>
#include <sstream>

namespace gesture_learning {

namespace rec = recognition;

class RecognitionNodelet : public nodelet::Nodelet {
 private:
  struct Pending {
    GestureSegment segment;
    ros::WallTime received;
  };

  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    updater_ = std::make_unique<diagnostic_updater::Updater>(nh, pnh, getName());
    updater_->setHardwareID("none");
    updater_->add("model", this, &RecognitionNodelet::diagnose);
    rec::RecognitionConfig c;
    try {
      common::SettingGroup settings = rec::recognitionSettings(c);
      readSettingsParams(pnh, settings);
      options_ = c.nodelet;
      if (options_.detectors_file.empty() || options_.classifier_file.empty())
        throw rec::ModelError("no model configured: set " + pnh.getNamespace() + "/nodelet/detectors_file and "
                              "nodelet/classifier_file (docs/MODEL_FORMATS.md)");
      rec::DetectorBank bank = rec::loadDetectorBank(options_.detectors_file);
      std::shared_ptr<const rec::ClassifierKind> classifier = rec::makeClassifier(options_.classifier_file);
      rec::checkModel(bank, *classifier, options_.expected_class_names, options_.expected_substrate_size);
      class_names_ = classifier->class_names;
      recogniser_ = std::make_unique<rec::Recogniser>(c.affinity, std::move(bank), std::move(classifier), c.min_frames);
      NODELET_INFO("Recognition: model %s + %s: %d detectors, S = %d, classifier %s, classes %zu",
                   options_.detectors_file.c_str(), options_.classifier_file.c_str(), recogniser_->bank().size(),
                   recogniser_->bank().substrate_size, recogniser_->classifier().kind().c_str(), class_names_.size());
    } catch (const std::exception& e) {
      // Bad settings or no usable model: no classification, but every segment gets an answer saying why.
      model_error_ = std::string("cannot classify: ") + e.what();
      NODELET_ERROR("Recognition: %s. The nodelet keeps running and reports valid = false for every segment.",
                    model_error_.c_str());
    }
    buffer_ = std::make_unique<rec::SegmentBuffer>(options_.buffer_seconds);  // defaults when the settings were bad

    gesture_pub_ = nh.advertise<GestureClassification>("gesture", 10);
    marker_pub_ = nh.advertise<visualization_msgs::Marker>("gesture_marker", 10);
    image_pub_ = nh.advertise<sensor_msgs::Image>("affinity_image", 2);
    graph_sub_ = nh.subscribe("features", 200, &RecognitionNodelet::onGraph, this);
    segment_sub_ = nh.subscribe("segment", 20, &RecognitionNodelet::onSegment, this);
    timer_ = nh.createWallTimer(ros::WallDuration(0.02), &RecognitionNodelet::onTimer, this);
    diagnostics_timer_ = nh.createWallTimer(ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) {
      updater_->force_update();  // wall time: a stalled sim clock must not silence the diagnostics
    });
  }

  // "model": the model error (set once in onInit, before the timer) or the model in use, and the answer counts.
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!recogniser_) {
      stat.summary(diagnostic_msgs::DiagnosticStatus::ERROR, model_error_);
    } else {
      stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "model loaded");
      stat.add("detectors file", options_.detectors_file);
      stat.add("classifier file", options_.classifier_file);
      stat.add("classifier", recogniser_->classifier().kind());
      std::string classes;
      for (const auto& n : class_names_) classes += (classes.empty() ? "" : ", ") + n;
      stat.add("classes", classes);
    }
    stat.add("segments classified", classified_);
    stat.add("segments not classified", unclassified_);
    stat.add("last error", last_error_);
  }

  void onGraph(const FeatureGraphConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!buffer_->add(fromMsg(*msg)))
      NODELET_WARN_THROTTLE(5.0, "Recognition: feature graph on %s went back in time (%.3f): buffer reset",
                            graph_sub_.getTopic().c_str(), msg->header.stamp.toSec());
    processPending(false);
  }

  void onSegment(const GestureSegmentConstPtr& msg) {
    if (msg->phase != GestureSegment::ENDED) return;
    std::lock_guard<std::mutex> lock(mutex_);
    pending_.push_back({*msg, ros::WallTime::now()});
    processPending(false);
  }

  void onTimer(const ros::WallTimerEvent&) {
    std::lock_guard<std::mutex> lock(mutex_);
    processPending(true);
  }

  // A segment is classified once a feature graph at or after its end has arrived (the segment message may
  // overtake its last graph), or after segment_wait_s with what is there.
  void processPending(bool timer) {
    while (!pending_.empty()) {
      const Pending& p = pending_.front();
      const bool complete = buffer_->covers(p.segment.end.toSec());
      const bool late = (ros::WallTime::now() - p.received).toSec() >= options_.segment_wait_s;
      if (!complete && !(timer && late)) return;
      classify(p);
      pending_.pop_front();
    }
  }

  void classify(const Pending& p) {
    const GestureSegment& seg = p.segment;
    const common::FeatureGraphSequence graphs = buffer_->take(seg.start.toSec(), seg.end.toSec());

    GestureClassificationPtr out;
    rec::Classification result;
    if (!recogniser_) {
      out = toMsg(seg, nullptr, model_error_, class_names_);
      NODELET_ERROR_THROTTLE(10.0, "Recognition: segment %u not classified: %s", seg.id, model_error_.c_str());
    } else {
      try {
        if (seg.end < seg.start) throw rec::InputError("segment end is before its start");
        result = recogniser_->classify(graphs);
        out = toMsg(seg, &result, "", class_names_);
      } catch (const std::exception& e) {
        std::ostringstream s;
        s << "segment " << seg.id << " [" << seg.start.toSec() << ", " << seg.end.toSec() << "] with "
          << graphs.size() << " buffered feature graph(s) on " << graph_sub_.getTopic() << ": " << e.what();
        out = toMsg(seg, nullptr, s.str(), class_names_);
        NODELET_WARN_THROTTLE(2.0, "Recognition: %s", s.str().c_str());
      }
    }
    if (out->valid) ++classified_;
    else ++unclassified_, last_error_ = out->error;
    out->header.stamp = ros::Time::now();
    out->processing_ms = static_cast<float>((ros::WallTime::now() - p.received).toSec() * 1000.0);
    gesture_pub_.publish(out);
    publishMarker(*out);
    if (out->valid && image_pub_.getNumSubscribers() > 0) publishImage(result.affinity, seg);
  }

  void publishMarker(const GestureClassification& c) {
    marker_pub_.publish(toGestureMarker(
        c, {options_.marker_frame, options_.marker_height, options_.text_size, options_.marker_lifetime}));
  }

  void publishImage(const cv::Mat& affinity, const GestureSegment& seg) {
    std_msgs::Header h;
    h.stamp = seg.end;
    h.frame_id = seg.header.frame_id;
    image_pub_.publish(toMonoImage(affinity, h));  // similarities are in [0, 1]
  }

  std::mutex mutex_;
  std::unique_ptr<rec::Recogniser> recogniser_;
  std::string model_error_;
  std::vector<std::string> class_names_;
  std::unique_ptr<rec::SegmentBuffer> buffer_;
  std::deque<Pending> pending_;
  rec::RecognitionNodeletOptions options_;  // buffer, wait and marker settings (recognition/config.h)
  ros::Subscriber graph_sub_, segment_sub_;
  ros::Publisher gesture_pub_, marker_pub_, image_pub_;
  ros::WallTimer timer_;
  std::uint64_t classified_ = 0, unclassified_ = 0;  // under mutex_, like classify()
  std::string last_error_;
  std::unique_ptr<diagnostic_updater::Updater> updater_;
  ros::WallTimer diagnostics_timer_;
};

}  // namespace gesture_learning

PLUGINLIB_EXPORT_CLASS(gesture_learning::RecognitionNodelet, nodelet::Nodelet)
