# The six image features of Suh & Kim (2000), Eq. (1), of the white square, as read in
# docs/paper_notes.md. Image frame: x right, y down; F1, F2 relative to the principal point.
std_msgs/Header header

bool valid            # false when no single convex quadrangle was found; then only reason is set
string reason         # why not valid, e.g. "cut_by_border: ..."; when valid, empty or why the servo must not arrive on these features (e.g. "over_exposed: ...")

# Corners 1..4 in absolute image coordinates [px], ordered as in the paper's Fig. 2:
# 1 top-left, 2 top-right, 3 bottom-left, 4 bottom-right.
float64[4] corners_x
float64[4] corners_y

float64 f1            # image of the square's centre, x, relative to the principal point [px]
float64 f2            # image of the square's centre, y, relative to the principal point [px]
float64 f3            # area of the quadrangle [px^2]
float64 f4            # x of the l12/l34 vanishing point minus the centre x [px]; +-1e6 when parallel
float64 f5            # y of the l13/l24 vanishing point minus the centre y [px]; +-1e6 when parallel
float64 f6            # rotation of the quadrangle about the optical axis [rad]
float64 f4_inverse    # fx / F4: continuous through parallel edges, ~ tan(yaw) [1]
float64 f5_inverse    # fy / F5: continuous through parallel edges, ~ tan(pitch) [1]

# The camera the features were measured with (the image's CameraInfo K): the fuzzy estimator's
# k_s f of Eq. (13)-(15) are fx and fy, F1, F2 are relative to (cx, cy) [px].
float64 fx
float64 fy
float64 cx
float64 cy

# Vanishing points in homogeneous absolute image coordinates (x, y, w), unit norm; w = 0 when
# the two edges are parallel.
float64[3] vanishing_point_12_34
float64[3] vanishing_point_13_24
