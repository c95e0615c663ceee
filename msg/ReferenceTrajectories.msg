# The trajectory library of Suh & Kim (2000), Sec. 3: the desired feature trajectories F3^R of
# the linear moves, keyed by delta F3 at D, as the ServoController runs on them. Published
# latched on reference_trajectories, so that a bag of a run holds everything retraining needs
# (learning::TrajectoryLibrary plus the start of each move; see ros/bag_io.h).
std_msgs/Header header
string name                            # name of the library (file field name)
string source                          # file it was loaded from, for messages
float64 sample_period                  # visual sampling period the trajectories were recorded with [s], > 0
ReferenceTrajectory[] trajectories     # at least one, strictly increasing delta_f3_at_d; index = trajectory_class
