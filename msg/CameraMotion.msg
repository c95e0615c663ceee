# Camera motion for one visual sampling period: the increments dX1..dX6 of Suh & Kim (2000), in
# the camera optical frame (REP 103: x right, y down, z forward) at the time the motion starts.
# On the SCARA only the translations and the rotation about y (the vertical line through the
# camera, y points down) are actuable; a non-zero rotation about x or z is reported and ignored.
std_msgs/Header header                # stamp: the image this motion answers; frame: camera_optical_frame
geometry_msgs/Vector3 translation     # dX1, dX2, dX3 along camera x, y, z [m]
geometry_msgs/Vector3 rotation        # dX4, dX5, dX6 about camera x, y, z [rad]; dX5 > 0 turns the view to the right
