"""The images of one camera topic of a bag, in recorded order, as BGR arrays (the ROS side of
gesture_learning.vision.labelled_frames)."""
from typing import Iterator, Tuple

import numpy as np

from gesture_learning.vision.labelled_frames import LabelError


def bag_images(path: str, topic: str) -> Iterator[Tuple[int, np.ndarray]]:
    """(index on the topic, BGR image); LabelError naming the bag and topic when it cannot be read or has no such
    image topic (the image topics it has are listed)."""
    import rosbag
    from cv_bridge import CvBridge, CvBridgeError
    try:
        bag = rosbag.Bag(path)
    except (OSError, rosbag.ROSBagException) as e:
        raise LabelError(f'{path}: cannot open bag: {e}') from None
    with bag:
        topics = bag.get_type_and_topic_info().topics
        if topics.get(topic) is None or topics[topic].msg_type != 'sensor_msgs/Image':
            images = sorted(t for t, info in topics.items() if info.msg_type == 'sensor_msgs/Image')
            raise LabelError(f'{path}: no sensor_msgs/Image topic {topic} (image topics: {", ".join(images) or "none"})')
        bridge = CvBridge()
        for index, (_, msg, _) in enumerate(bag.read_messages(topics=[topic])):
            try:
                yield index, bridge.imgmsg_to_cv2(msg, 'bgr8')
            except CvBridgeError as e:
                raise LabelError(f'{path}: {topic} image {index} (encoding {msg.encoding!r}): {e}') from None
