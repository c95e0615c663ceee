<library path="lib/libfuzzy_visual_servo_nodelets">
  <class name="fuzzy_visual_servo/FeatureExtractor" type="fuzzy_visual_servo::FeatureExtractorNodelet"
         base_class_type="nodelet::Nodelet">
    <description>
      Finds the white square in camera/image_raw and publishes the paper's features F1..F6 (Eq. 1)
      on features, with a lazily drawn overlay on features/debug_image.
    </description>
  </class>
</library>
