# The relative pose of the square estimated by the fuzzy rules of Suh & Kim (2000), §2 and §4.
std_msgs/Header header      # stamp and frame of the features it was computed from

bool valid                  # false when the features were not valid; then only reason is set
string reason

float64 alpha               # relative pitch, Eq. (2) with F5 [rad]
float64 beta                # relative yaw, Eq. (2) with F4 [rad]
float64 gamma               # relative roll from F6 [rad]
float64 z                   # estimated camera-object distance Z_c*, Eq. (18) [m]
float64 f3_hat              # area corrected for the relative angles, Eq. (17) [px^2]
float64 g_alpha             # gaze pitch angle, Eq. (15) [rad]
float64 g_beta              # gaze yaw angle, Eq. (14) [rad]
