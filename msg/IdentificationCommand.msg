# One image of an identification move (sweep_driver, launch/record_sweep.launch; retrain --identify):
# the image of header.stamp on sweep/image_raw, and the motion along the line of sight commanded in
# answer to it. A move starts with the camera at rest; its images are one visual period apart.
std_msgs/Header header   # stamp and frame of that image
uint32 run               # the move (0: the first; a move started again after a lost image is a new one)
uint32 sample            # the image's place in its move (0: the first, taken at rest)
float64 command          # deltaX3 commanded in answer to the image: camera optical z over one visual period [m]
