# State of the two-phase visual servo of Suh & Kim (2000), §4 (Fig. 1), after one visual sample.
# Published by the ServoController nodelet for every image it answers.
uint8 IDLE = 0        # not started, or stopped: zero motion
uint8 A_TO_D = 1      # F3 < F3^D: along the line of sight at full speed, holding the gaze
uint8 D_TO_T = 2      # F3 >= F3^D: along the straight line to T, step from the FMFNN (Eq. 12, 20)
uint8 ARRIVED = 3     # at T within the tolerances: zero motion
uint8 LOST = 4        # features not valid: the camera stops until the square is seen again (the
                      # predictive law's first LOST motion takes back what is still under way,
                      # then zero; the paper's law commands zero)

std_msgs/Header header     # stamp and frame of the image this state answers
uint8 phase                # one of the constants above
string phase_name          # "IDLE", "A_TO_D", "D_TO_T", "ARRIVED" or "LOST"
uint32 trial               # number of start calls so far; 0 before the first
uint32 samples_in_phase    # visual samples since the phase began [samples]

float64 f3                 # measured area of the square [px^2]
float64 f3_reference       # desired area F3^R(t) of the nearest trajectory class in D_TO_T, else 0 [px^2]
float64 f3_equivalent      # area the learning path shows at the estimated distance to T [px^2]
float64 delta_f3           # F3 change per sample; frozen at its value at D once in D_TO_T [px^2/sample]
float64 approach_step      # Psi of Eq. (12), the D->T step along the line to T [m]

float64 position_error     # estimated distance from the camera to T [m]
float64 yaw_error          # estimated relative yaw beta of the square [rad]
float64 gaze_error         # gaze angle g_beta, Eq. (14) [rad]
string reason              # LOST: why the image was not usable (the features' or the estimate's reason, "stale: no estimate" when the estimate never came); an arrival refused: why; else empty
