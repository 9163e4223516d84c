// ImageCopyCheck: receives images as a consumer nodelet should (ConstPtr callback, cv_bridge::toCvShare) and
// publishes CopyStats after every frame. Parameter `copy_images` (imageCopyCheckSettings) switches to
// cv_bridge::toCvCopy; it exists so a rostest can show that the check really catches a consumer that copies.
#include "gesture_learning/common/copy_auditor.h"
#include "gesture_learning/ros/msg_conversion.h"
#include "gesture_learning/ros/settings_params.h"
#include "gesture_learning/ros/wiring_settings.h"
using gesture_learning::common::CopyAuditor;

#include <cv_bridge/cv_bridge.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>

#include <memory>
#include <pluginlib/class_list_macros.hpp>

namespace gesture_learning {

class ImageCopyCheckNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    ImageCopyCheckOptions options;
    const std::string problem = nodeletSettingsProblem(getPrivateNodeHandle(), options, imageCopyCheckSettings);
    if (!problem.empty()) {
      NODELET_ERROR("ImageCopyCheck: bad settings, the check is off: %s", problem.c_str());
      return;
    }
    copy_images_ = options.copy_images;
    stats_publisher_ = getNodeHandle().advertise<gesture_learning::CopyStats>("copy_stats", 10);
    // the auditor exists before the first frame can arrive
    auditor_ = std::make_unique<CopyAuditor>(getNodeHandle().resolveName("image"));
    subscriber_ = getNodeHandle().subscribe("image", 5, &ImageCopyCheckNodelet::onImage, this);
  }

  void onImage(const sensor_msgs::ImageConstPtr& image) {
    cv_bridge::CvImageConstPtr view;
    try {
      view = copy_images_ ? cv_bridge::toCvCopy(image, image->encoding) : cv_bridge::toCvShare(image, image->encoding);
    } catch (const cv_bridge::Exception& e) {
      NODELET_ERROR_THROTTLE(5.0, "ImageCopyCheck: cannot convert image on %s: %s", subscriber_.getTopic().c_str(),
                             e.what());
      return;
    }
    auditor_->audit(image->header.seq, image.get(), view->image.data);
    stats_publisher_.publish(toMsg(auditor_->counts(), auditor_->topic(), image->header.stamp));
  }

  bool copy_images_ = false;
  std::unique_ptr<CopyAuditor> auditor_;
  ros::Subscriber subscriber_;
  ros::Publisher stats_publisher_;
};

}  // namespace gesture_learning

PLUGINLIB_EXPORT_CLASS(gesture_learning::ImageCopyCheckNodelet, nodelet::Nodelet)
