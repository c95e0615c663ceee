# Control law "paper" of the ServoController (fuzzy_visual_servo/ServoController, parameter `law`):
# Eq. (14)-(24) of Suh & Kim (2000) as docs/paper_notes.md reads them, on each image as it is.
# The controller knows nothing of the robot: no model of the motion still under way, no cap on
# the D->T step but the robot's own limits (max_translation per axis, max_rotation); the learned
# FMFNN networks and the interpolation of Eq. (12) alone decide deltaX3. Arrival needs two
# consecutive images within the tolerances (nothing else tells it the camera has stopped).
# Loaded by `experiment --law paper` and by `roslaunch fuzzy_visual_servo demo.launch law:=paper`
# (into the nodelet's private namespace); the keys are the nodelet's parameter names.
law: paper
# Gain k_p on the gaze error in D->T, Eq. (23), (24); 0 < k_p <= 1 [1].
kp: 0.7
# The paper's law has no model of the square's motion: when tracking (Fig. 11) it keeps
# servoing to T with the networks' step, and the one-sample delay shows as a steady error.
predict_target_motion: false
