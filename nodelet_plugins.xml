<library path="lib/libfuzzy_visual_servo_nodelets">
  <class name="fuzzy_visual_servo/FeatureExtractor" type="fuzzy_visual_servo::FeatureExtractorNodelet"
         base_class_type="nodelet::Nodelet">
    <description>
      Finds the white square in camera/image_raw and publishes the paper's features F1..F6 (Eq. 1)
      on features, with a lazily drawn overlay on features/debug_image.
    </description>
  </class>
  <class name="fuzzy_visual_servo/FuzzyEstimator" type="fuzzy_visual_servo::FuzzyEstimatorNodelet"
         base_class_type="nodelet::Nodelet">
    <description>
      Estimates the relative yaw, pitch, roll and distance of the square and the gaze angles from
      features with the fuzzy rule tables of Eq. (2), (17), (18); publishes estimate. The
      reload_tables service swaps in new table files only when all of them are valid.
    </description>
  </class>
  <class name="fuzzy_visual_servo/ScaraSim" type="fuzzy_visual_servo::ScaraSimNodelet"
         base_class_type="nodelet::Nodelet">
    <description>
      Bullet-simulated four-axis SCARA with an eye-in-hand camera and the white square: drives
      /clock, publishes joint_states, TF, camera images and ground truth, executes camera_motion,
      and offers reset, linear_move and set_object_motion.
    </description>
  </class>
  <class name="fuzzy_visual_servo/ServoController" type="fuzzy_visual_servo::ServoControllerNodelet"
         base_class_type="nodelet::Nodelet">
    <description>
      The two-phase fuzzy visual servo of Suh and Kim (§4): pairs features and estimate by stamp,
      publishes camera_motion answering every image (zero when idle, arrived or lost), servo_state,
      and trajectory_samples during D-&gt;T; start, stop and reload_tables services.
    </description>
  </class>
  <class name="fuzzy_visual_servo/ServoMarkers" type="fuzzy_visual_servo::ServoMarkersNodelet"
         base_class_type="nodelet::Nodelet">
    <description>
      rviz markers of the servo on servo_markers (target T, point D, the line D->T, the camera's
      path, the square's face, the phase) and the estimated square as the TF frame
      object_estimate; works from a live pipeline or a played bag.
    </description>
  </class>
</library>
