<library path="lib/libgesture_learning_nodelets">
  <class name="gesture_learning/TestPattern" type="gesture_learning::TestPatternNodelet" base_class_type="nodelet::Nodelet">
    <description>Publishes a moving test image (rgb8) as a shared pointer and registers it for zero-copy checks.</description>
  </class>
  <class name="gesture_learning/ImageCopyCheck" type="gesture_learning::ImageCopyCheckNodelet" base_class_type="nodelet::Nodelet">
    <description>Subscribes to an image topic and publishes CopyStats: how many images arrived without a copy.</description>
  </class>
  <class name="gesture_learning/Simulator" type="gesture_learning::SimulatorNodelet" base_class_type="nodelet::Nodelet">
    <description>Two simulated NAOs (Bullet, IK primitives, LEDs): head cameras as zero-copy images, /clock, tf, joint states, ground-truth primitive events, ExecutePrimitive action and SetLeds service per robot.</description>
  </class>
  <class name="gesture_learning/Perception" type="gesture_learning::PerceptionNodelet" base_class_type="nodelet::Nodelet">
    <description>Vision of one camera: subject detection, limbs, feature graphs, gesture segments, feedback light, debug image.</description>
  </class>
</library>
