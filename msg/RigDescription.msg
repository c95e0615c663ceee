# What a run's images were made with: the robot that carried the camera, the white square and
# the camera, so that a recording says what it was made on and `retrain` can refuse one made on
# another rig than the tables' (learning::RecordingRig, docs/record_retrain.md). Published
# latched on rig_description by ScaraSim, and written into the bags of `experiment ... --bag`;
# a recording of a real robot has none unless the user publishes one, and retrain then checks
# only the camera its features were measured in.
std_msgs/Header header
string scenario        # name (without folders) of the scenario file the rig was loaded from; empty when none
string robot           # "scara" or "free_camera", as scenario files name them
float64 object_side    # side of the white square [m], > 0
# The camera's own intrinsics (its CameraInfo K); the features may be measured in the pixels of
# another, the tables' reference camera (ImageFeatures fx, fy, cx, cy).
float64 fx             # [px]
float64 fy             # [px]
float64 cx             # [px]
float64 cy             # [px]
uint32 width           # [px]
uint32 height          # [px]
