# One view of the calibration sweeps (sweep_driver, launch/record_sweep.launch; calibrate --bag):
# the image of header.stamp on sweep/image_raw was taken with the camera at rest at this view.
std_msgs/Header header   # stamp and frame of that image
string sweep             # "yaw", "pitch" or "range"
float64 setting          # the square's relative yaw or pitch [rad], or its distance along the camera axis [m]
uint32 index             # the view's place in the sweeps (0: the first yaw angle)
