# One image of a linear move to T (sweep_driver ~linear_move_starts, launch/record_sweep.launch;
# retrain --linear-moves): the image of header.stamp on sweep/image_raw, taken while the driver
# commands the straight line from a start L_i to T with a trapezoidal speed profile (paper Sec. 3,
# Fig. 6; Sec. 5's L1..L4). A move starts with the camera at rest at L_i; its images are one visual
# period apart; it ends once the camera has come to rest at T after the plan's end.
std_msgs/Header header            # stamp and frame of that image
uint32 run                        # the move (0: the first; a move started again after a lost image is a new one)
uint32 sample                     # the image's place in its move (0: the first, taken at rest at the start)
float64 plan_time                 # [s] the plan's time at this image: sample * visual period
float64 deceleration_start_time   # [s] on the plan's clock, when the commanded speed starts to fall (t_D)
float64 plan_end_time             # [s] on the plan's clock, when the commanded motion ends
string world_frame                # the frame of start and target (TF), e.g. world
geometry_msgs/Point start         # L_i [m]
geometry_msgs/Point target        # T [m]: the camera's place at the end of the move
bool last                         # the move's last image: the camera at rest at T
