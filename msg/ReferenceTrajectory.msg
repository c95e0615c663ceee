# One desired feature trajectory F3^R(t) of Suh & Kim (2000), Sec. 3, field for field
# learning::DesiredTrajectory: the image area of the square at every visual sample while the
# robot's own linear move carried the camera from D to T. Element of ReferenceTrajectories.
float64 delta_f3_at_d        # delta F3 at the crossing of F3^D, identifies the class [px^2/sample], > 0
float64 f3_at_d              # F3^D, area at D [px^2]
float64 f3_at_t              # F3^T, area at the target, the set point [px^2], > f3_at_d
float64 crossing_offset      # how long before f3[0] the area crossed F3^D [visual samples], in [0, 1)
float64[] f3                 # F3^R(t) for t = 0, 1, ... visual samples after D [px^2], at least 2
float64[] distance_to_target # camera to T at the same samples [m]; empty when not measured
bool start_known             # whether start holds the start of the linear move
geometry_msgs/Point start    # L_i, where the linear move began, robot frame [m]; what closed-loop retraining servos from
