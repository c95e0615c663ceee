# FuzzyEstimator nodelet (fuzzy_visual_servo/FuzzyEstimator): private parameters.
# yaw_table, pitch_table, range_table (paths of rule table files) are set by
# launch/fuzzy_estimator.launch from its rules_dir argument; change them and call
# ~reload_tables to swap tables at run time. The rest are dynamic_reconfigure parameters
# (cfg/FuzzyEstimator.cfg). k_s f of Eq. (13)-(15) is no parameter: the features carry the
# focal lengths of the camera_info they were measured with. The range table is in px^2 of the
# camera it was calibrated with (config/rules: fx fy = 750^2); another camera needs its own
# (rosrun fuzzy_visual_servo calibrate).

# Factor from the feature F6 to the relative roll [1].
roll_scale: 1.0
# true: size correction along the line of sight (exact off-axis); false: Eq. (17) as printed.
perspective_size_correction: true
