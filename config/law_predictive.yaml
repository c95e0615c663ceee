# Control law "predictive" of the ServoController (fuzzy_visual_servo/ServoController, parameter
# `law`): the paper's law (config/law_paper.yaml) acting on where the camera will be when its
# command starts. Our addition, docs/paper_notes.md "Delay and lag": the robot executes a command
# one visual sample after the image it answers and follows it through the lag a/(s + a)
# (lag_pole, sample_period), so the controller predicts the motion commanded but not yet
# executed, plans in the camera frame of the next image, and takes back the part of the pending
# motion across the line to T. The D->T step along the line is still the learned networks'
# (Eq. 12, 20) and is not capped; `experiment ablation` shows that replacing the networks breaks
# it. Arrival: the predicted pending motion has run out and the image is within the tolerances.
# Loaded by `experiment --law predictive` and by `roslaunch fuzzy_visual_servo demo.launch
# law:=predictive` (into the nodelet's private namespace); the keys are the nodelet's parameters.
law: predictive
# Gain k_p on the gaze error in D->T, Eq. (23), (24); 0 < k_p <= 1 [1].
kp: 0.7
# When tracking (Fig. 11): estimate the square's motion with an alpha-beta tracker of T, feed one
# sample of it forward and aim where T will be when the command has been executed; the networks'
# step closes what is left.
predict_target_motion: true
# alpha and beta of the alpha-beta tracker of T, each in (0, 1] [1].
target_position_gain: 0.25
target_velocity_gain: 0.05
