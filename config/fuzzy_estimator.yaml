# FuzzyEstimator nodelet (fuzzy_visual_servo/FuzzyEstimator): private parameters.
# yaw_table, pitch_table, range_table (paths of rule table files) are set by
# launch/fuzzy_estimator.launch from its rules_dir argument; change them and call
# ~reload_tables to swap tables at run time. The rest are dynamic_reconfigure parameters
# (cfg/FuzzyEstimator.cfg).

# Focal length times image scale, k_s f of Eq. (13)-(15) [px]; 750 for the simulated camera.
focal_length_px: 750.0
# Factor from the feature F6 to the relative roll [1].
roll_scale: 1.0
# true: size correction along the line of sight (exact off-axis); false: Eq. (17) as printed.
perspective_size_correction: true
