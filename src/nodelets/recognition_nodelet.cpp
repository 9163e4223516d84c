// Recognition: buffers a robot's feature graphs and classifies every finished gesture segment
// (string of feature graphs -> affinity matrix -> detector bank -> classifier, src/recognition).
// Subscribes  features (FeatureGraph), segment (GestureSegment; ENDED ones are classified)
// Publishes   gesture (GestureClassification), gesture_marker (visualization_msgs/Marker, text above the
//             observed robot), affinity_image (mono8 N x N affinity matrix; computed only while subscribed)
// Parameters  config/recognition.yaml, loaded into the private namespace (affinity/*, min_frames, nodelet/*).
// Without a usable model it keeps running and answers every segment with valid = false and the reason.
#include "conversions.h"

#include "gesture_learning/FeatureGraph.h"
#include "gesture_learning/GestureClassification.h"
#include "gesture_learning/GestureSegment.h"
#include "gesture_learning/recognition/config.h"
#include "gesture_learning/recognition/model.h"
#include "gesture_learning/recognition/segment_buffer.h"

#include <cv_bridge/cv_bridge.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/image_encodings.h>
#include <visualization_msgs/Marker.h>

#include <boost/make_shared.hpp>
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
    rec::AffinityParams a;
    pnh.param("affinity/position_weight", a.position_weight, a.position_weight);
    pnh.param("affinity/length_weight", a.length_weight, a.length_weight);
    pnh.param("affinity/angle_weight", a.angle_weight, a.angle_weight);
    pnh.param("affinity/missing_vertex_cost", a.missing_vertex_cost, a.missing_vertex_cost);
    pnh.param("affinity/missing_edge_cost", a.missing_edge_cost, a.missing_edge_cost);
    pnh.param("affinity/detail_weight", a.detail_weight, a.detail_weight);
    pnh.param("affinity/max_details_per_hand", a.max_details_per_hand, a.max_details_per_hand);
    pnh.param("affinity/sigma", a.sigma, a.sigma);
    pnh.param("affinity/threshold", a.threshold, a.threshold);
    int min_frames = 3;
    pnh.param("min_frames", min_frames, 3);
    std::string detectors_file, classifier_file;
    pnh.param<std::string>("nodelet/detectors_file", detectors_file, "");
    pnh.param<std::string>("nodelet/classifier_file", classifier_file, "");
    std::vector<std::string> expected_names;
    pnh.getParam("nodelet/expected_class_names", expected_names);
    int expected_size = 0;
    pnh.param("nodelet/expected_substrate_size", expected_size, 0);
    pnh.param("nodelet/buffer_seconds", buffer_seconds_, 30.0);
    pnh.param("nodelet/segment_wait_s", segment_wait_s_, 0.5);
    buffer_ = std::make_unique<rec::SegmentBuffer>(buffer_seconds_);
    pnh.param<std::string>("nodelet/marker_frame", marker_frame_, "demonstrator/base_footprint");
    pnh.param("nodelet/marker_height", marker_height_, 0.75);
    pnh.param("nodelet/marker_lifetime", marker_lifetime_, 5.0);
    pnh.param("nodelet/text_size", text_size_, 0.08);

    try {
      rec::validateParams(a, pnh.getNamespace() + "/affinity");
      if (detectors_file.empty() || classifier_file.empty())
        throw rec::ModelError("no model configured: set " + pnh.getNamespace() + "/nodelet/detectors_file and "
                              "nodelet/classifier_file (docs/MODEL_FORMATS.md)");
      rec::DetectorBank bank = rec::loadDetectorBank(detectors_file);
      rec::Classifier classifier = rec::loadClassifier(classifier_file);
      rec::checkModel(bank, classifier, expected_names, expected_size);
      class_names_ = classifier.class_names;
      recogniser_ = std::make_unique<rec::Recogniser>(a, std::move(bank), std::move(classifier), min_frames);
      NODELET_INFO("Recognition: model %s + %s: %d detectors, S = %d, classes %zu", detectors_file.c_str(),
                   classifier_file.c_str(), recogniser_->bank().size(), recogniser_->bank().substrate_size,
                   class_names_.size());
    } catch (const std::exception& e) {
      model_error_ = std::string("cannot classify: ") + e.what();
      NODELET_ERROR("Recognition: %s. The nodelet keeps running and reports valid = false for every segment.",
                    model_error_.c_str());
    }

    gesture_pub_ = nh.advertise<GestureClassification>("gesture", 10);
    marker_pub_ = nh.advertise<visualization_msgs::Marker>("gesture_marker", 10);
    image_pub_ = nh.advertise<sensor_msgs::Image>("affinity_image", 2);
    graph_sub_ = nh.subscribe("features", 200, &RecognitionNodelet::onGraph, this);
    segment_sub_ = nh.subscribe("segment", 20, &RecognitionNodelet::onSegment, this);
    timer_ = nh.createWallTimer(ros::WallDuration(0.02), &RecognitionNodelet::onTimer, this);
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
      const bool late = (ros::WallTime::now() - p.received).toSec() >= segment_wait_s_;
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
    out->header.stamp = ros::Time::now();
    out->processing_ms = static_cast<float>((ros::WallTime::now() - p.received).toSec() * 1000.0);
    gesture_pub_.publish(out);
    publishMarker(*out);
    if (out->valid && image_pub_.getNumSubscribers() > 0) publishImage(result.affinity, seg);
  }

  void publishMarker(const GestureClassification& c) {
    auto m = boost::make_shared<visualization_msgs::Marker>();
    m->header.frame_id = marker_frame_;
    m->header.stamp = ros::Time(0);  // latest transform: the marker follows the robot
    m->ns = "gesture";
    m->id = 0;
    m->type = visualization_msgs::Marker::TEXT_VIEW_FACING;
    m->action = visualization_msgs::Marker::ADD;
    m->pose.position.z = marker_height_;
    m->pose.orientation.w = 1.0;
    m->scale.z = text_size_;
    m->color.a = 1.0;
    std::ostringstream s;
    if (c.valid) {
      s << c.label << " " << std::fixed << std::setprecision(0) << 100.0 * c.confidence << " %";
      m->color.r = 0.2f, m->color.g = 1.0f, m->color.b = 0.2f;
    } else {
      s << "? (cannot classify)";
      m->color.r = 1.0f, m->color.g = 0.3f, m->color.b = 0.3f;
    }
    m->text = s.str();
    m->lifetime = ros::Duration(marker_lifetime_);
    marker_pub_.publish(m);
  }

  void publishImage(const cv::Mat& affinity, const GestureSegment& seg) {
    cv::Mat mono;
    affinity.convertTo(mono, CV_8U, 255.0);  // similarities are in [0, 1]
    std_msgs::Header h;
    h.stamp = seg.end;
    h.frame_id = seg.header.frame_id;
    sensor_msgs::ImagePtr img = cv_bridge::CvImage(h, sensor_msgs::image_encodings::MONO8, mono).toImageMsg();
    image_pub_.publish(img);
  }

  std::mutex mutex_;
  std::unique_ptr<rec::Recogniser> recogniser_;
  std::string model_error_;
  std::vector<std::string> class_names_;
  std::unique_ptr<rec::SegmentBuffer> buffer_;
  std::deque<Pending> pending_;
  double buffer_seconds_ = 30.0, segment_wait_s_ = 0.5;
  std::string marker_frame_;
  double marker_height_ = 0.75, marker_lifetime_ = 5.0, text_size_ = 0.08;
  ros::Subscriber graph_sub_, segment_sub_;
  ros::Publisher gesture_pub_, marker_pub_, image_pub_;
  ros::WallTimer timer_;
};

}  // namespace gesture_learning

PLUGINLIB_EXPORT_CLASS(gesture_learning::RecognitionNodelet, nodelet::Nodelet)
