# ServoController nodelet (fuzzy_visual_servo/ServoController): private parameters.
# fmfnn_file, trajectory_library_file and range_table (paths of table files) are set by
# launch/servo_controller.launch from its rules_dir argument; change them and call
# ~reload_tables (while the servo is idle or arrived) to swap tables at run time.
# The first group is read at start-up and on ~reload_tables; the second is also dynamically
# reconfigurable (cfg/ServoController.cfg).

# The control law is set by the law file servo_controller.launch loads after this one
# (config/law_paper.yaml or config/law_predictive.yaml, its `law` argument): `law` (read at
# start-up: paper | predictive; default predictive), and its kp and target-motion settings.

# --- read at start-up ---------------------------------------------------------------------
# Not set here, so that they follow the trajectory library; set them to override:
#   f3_at_d [px^2]: F3^D, the area at which D->T begins; by default F3^D of the trajectory class
#     that passes D at full speed (the largest approach step at D), as the `experiment` tool does.
#   sample_period [s], lag_pole [1/s], command_delay_samples [samples]: the predictive law's
#     model of the robot (visual period; pole a of each axis' lag a/(s + a), paper Fig. 6: 6.5;
#     samples from the image a command answers to the start of its execution, Sec. 5: one, at
#     most 10). By default the plant the trajectory library records (`plant:` in
#     trajectories.yaml, written by `experiment train`); a value set here overrides it and the
#     nodelet warns, naming both.
# Z_T: T lies this far in front of the square, on its normal [m] (scenario: 24.7 cm).
target_distance: 0.247
# true: an image's age is the arrival time less its header.stamp, in visual periods (rounded, at
# most 10), and the predictive law plans over it, so that an image that arrives late is acted on
# as late; false: every image is taken as fresh (a camera whose stamps are on another clock).
image_age_from_stamp: true
# Wall time features may wait for their estimate, or a running servo for features, before the
# input is stale [s], (0, 60]: such features are answered as a lost target (LOST on servo_state,
# the motion under way taken back, no motion after), and no features at all is logged. Below
# ScaraSim's command_timeout (5 s), so that the lockstep hears of it first. Raised to two visual
# periods (sample_period), with a warning, where below (a slow camera).
stale_timeout: 2.0
# false on the SCARA: deltaX4 (pitch, Eq. 23) and deltaX6 (roll) are computed but never commanded.
pitch_and_roll_actuated: false

# Online learning (paper Sec. 3), read at start-up and on ~reload_tables.
# true: every trial is a learning trial: in D->T an FmfnnTrainer learns Eq. (11) online and gives
# the approach step deltaX3 (along the line of sight); after the desired trajectory's length
# plus learning_hold_samples the trial ends (IDLE) and the class's network is the learnt one.
learn: false
# The class every learning trial trains, 0..classes-1: a trial then runs as `experiment train`
# runs it (the paper's law, A->D at the speed the class passes D with, D->T from its F3^D; start it
# where the trajectory library's provenance start_<class> says); -1: the class nearest the delta
# F3 measured at D, with the servo's own law and speed.
learn_class: -1
# D->T samples per learning trial after F3^R has ended, at the set point F3^T: they teach the stop
# (experiment train's default).
learning_hold_samples: 15
# Not set here, so that they follow what fmfnn_file records (retrain's defaults too); set them to
# override: learning_rule (printed | paper_sign | membership_weighted), eta (learning rate
# [m/px^2]), credit_delay (samples back the error of Eq. (11) is charged, 0..16).
# Where ~save_tables writes the learnt set (atomically; never fmfnn_file itself). Empty: set it
# before calling ~save_tables.
learned_fmfnn_file: ""

# --- dynamically reconfigurable -------------------------------------------------------------
# Gain k_p on the gaze error in D->T, Eq. (23), (24); 0 < k_p <= 1 [1].
kp: 0.7
# Arrival: largest estimated distance from the camera to T [m].
position_tolerance: 3.0e-4
# Arrival: largest relative yaw beta and gaze angle g_beta [rad] (0.2 deg).
angle_tolerance: 0.0035
# A->D translation per visual sample along the line of sight, the maximum speed [m] (11 mm).
approach_step: 0.011
# Largest commanded translation per axis per visual sample [m] (paper Sec. 5: 11 mm).
max_translation: 0.011
# g_beta_m, largest commanded rotation per visual sample [rad] (5 deg).
max_rotation: 0.0872664625997165
# deltaX6 = roll_gain gamma, gamma the square's roll seen from the camera; only where roll is actuated [1].
roll_gain: 0.5
# true: keep servoing at T to follow a moving square (Fig. 11) instead of stopping.
track: false
# In tracking, estimate the square's motion from successive images and aim where T will be
# (predictive law only; the law file sets it).
predict_target_motion: false
# alpha and beta of the alpha-beta tracker of T when predicting its motion, each in (0, 1] [1].
target_position_gain: 0.25
target_velocity_gain: 0.05
