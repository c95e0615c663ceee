# The paper's scenario with another camera: non-square pixels and the principal point off the
# image centre (test/ros/anisotropic_camera.test). fx fy = 750^2 px^2, the product the shipped
# range table was calibrated with, so that the area rules still hold.
extends: ../../config/scenario_paper.yaml
camera:
  sensor_width: 0.006          # [m] fx = 0.0075 * 640 / 0.006 = 800 px
  sensor_height: 0.00512       # [m] fy = 0.0075 * 480 / 0.00512 = 703.125 px
  principal_point_offset: [-19.5, 20.5]  # [px] cx = 300, cy = 260
