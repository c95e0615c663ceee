# The paper's scenario through a wider lens, f = 6 mm (fx = fy = 600 px), with the shipped tables
# of the 7.5 mm camera (test/ros/demo_servo_other_camera.test, issue 23). Before the features
# were measured in the tables' camera's pixels, the servo reported ARRIVED 49 mm from T here.
extends: ../../config/scenario_paper.yaml
camera:
  focal_length: 0.006          # [m] fx = 0.006 * 640 / 0.0064 = 600 px
