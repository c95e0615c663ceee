# ServoMarkers nodelet (fuzzy_visual_servo/ServoMarkers): private parameters, read at start-up.
# Loaded by launch/demo.launch and launch/view.launch.

# TF frames: the fixed frame the path and D are kept in, the square's frame (the simulator's
# object; on a real set-up, whatever frame a calibration gives the square), and the camera's
# optical frame (x right, y down, z along the line of sight).
world_frame: world
object_frame: object
camera_frame: camera_optical_frame
# Z_T [m]: distance of T in front of the square's face, as in the servo's target (paper Sec. 5).
target_distance: 0.247
# Side of the square [m], for the face marker.
object_side: 0.04
# Depth of the camera's view frustum drawn from camera/camera_info [m]; 0 = none. For the free
# camera (robot:=free_camera), which has no robot model, this is what shows it.
frustum_depth: 0.05
# Camera path points kept per trial; the oldest go first beyond this.
max_path_points: 4000
