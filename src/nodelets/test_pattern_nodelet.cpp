// TestPattern: publishes a moving colour pattern as sensor_msgs/Image, the way every image producer of this
// package must (a fresh boost::shared_ptr per frame, never touched after publish), and registers each frame in
// ImageProvenance so consumers in the same manager can prove they received it without a copy.
#include "gesture_learning/common/image_provenance.h"
#include "gesture_learning/ros/settings_params.h"
#include "gesture_learning/ros/wiring_settings.h"

#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/image_encodings.h>

#include <boost/make_shared.hpp>
#include <pluginlib/class_list_macros.hpp>

namespace gesture_learning {

class TestPatternNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    TestPatternOptions options;
    const std::string problem = nodeletSettingsProblem(getPrivateNodeHandle(), options, testPatternSettings);
    if (!problem.empty()) {
      NODELET_ERROR("TestPattern: bad settings, no images: %s", problem.c_str());
      return;
    }
    width_ = options.width;
    height_ = options.height;
    const double rate_hz = options.rate;
    publisher_ = getNodeHandle().advertise<sensor_msgs::Image>("image", 5);
    topic_ = publisher_.getTopic();
    timer_ = getNodeHandle().createWallTimer(ros::WallDuration(1.0 / rate_hz), &TestPatternNodelet::publishFrame, this);
  }

  void publishFrame(const ros::WallTimerEvent&) {
    auto image = boost::make_shared<sensor_msgs::Image>();
    image->header.stamp = ros::Time::now();
    image->header.frame_id = "test_camera";
    image->header.seq = ++seq_;
    image->width = width_;
    image->height = height_;
    image->encoding = sensor_msgs::image_encodings::RGB8;
    image->step = width_ * 3;
    image->data.resize(static_cast<std::size_t>(image->step) * height_);
    const int band = static_cast<int>(seq_ % width_);
    for (int y = 0; y < height_; ++y) {
      for (int x = 0; x < width_; ++x) {
        std::uint8_t* px = &image->data[static_cast<std::size_t>(y) * image->step + 3 * x];
        px[0] = static_cast<std::uint8_t>(x * 255 / width_);
        px[1] = static_cast<std::uint8_t>(y * 255 / height_);
        px[2] = std::abs(x - band) < 8 ? 255 : 0;
      }
    }
    common::ImageProvenance::instance().registerPublished(topic_, image->header.seq, image.get(), image->data.data());
    publisher_.publish(image);  // the shared pointer itself: same-process subscribers get this very object
  }

  int width_ = 0;
  int height_ = 0;
  std::uint32_t seq_ = 0;
  std::string topic_;
  ros::Publisher publisher_;
  ros::WallTimer timer_;
};

}  // namespace gesture_learning

PLUGINLIB_EXPORT_CLASS(gesture_learning::TestPatternNodelet, nodelet::Nodelet)
