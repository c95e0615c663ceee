# Simulated experiment of Suh & Kim (2000), Sec. 5: a four-axis SCARA with a B/W CCD camera on its
# rolling axis, servoing on a 4 x 4 cm white square. Read by sim::loadScenario (sim/scenario.h);
# every field is required. SI units throughout (m, rad, s); the paper's centimetres are quoted in
# the comments. The robot frame is the URDF's base_link (urdf/scara.urdf): z up.

timing:
  physics_step: 0.001          # [s] Bullet integration step, at least 1e-5 (sim::kMinPhysicsStep)
  control_period: 0.040        # [s] robot control period, joint set points (paper: 40 ms); multiple of physics_step
  visual_period: 0.160         # [s] visual sampling period (paper: 160 ms); multiple of control_period, at most 20000 physics steps
  command_delay_samples: 1     # [samples] a command given after image n is executed from sample n + this
                               # (paper Sec. 5: one visual sample of computational delay)

motion:
  lag_pole: 6.5                # [1/s] each translation axis follows its reference as 6.5/(s + 6.5) (paper Sec. 3, Fig. 6)
  rotation_lag_pole: 6.5       # [1/s] the same for the heading (rotation about camera y)
  max_translation_per_sample: 0.011  # [m] δX_max = δY_max = δZ_max per visual sample (paper: 11 mm / 160 ms)
  max_rotation_per_sample: 0.08726646259971647  # [rad] g_βm per visual sample; our choice (5 deg), the paper gives none
  linear_move_acceleration: 0.06     # [m/s^2] acceleration of the linear move's trapezoidal profile; our choice
                                     # (docs/paper_notes.md, "One D"): L1 -> T (12.3 cm) cruises at top speed
                                     # before its D (5.2 cm before T), which L2..L4 pass still speeding up or
                                     # already slowing, at about 68, 62 and 34 mm/s, so their delta_F3 at D
                                     # (keys 319 .. 698 px^2) span the approaches from A1..A4 (410 .. 660)
  arrival_position_tolerance: 1.0e-5 # [m] a linear move is done when the camera is this close to the target
  arrival_yaw_tolerance: 1.0e-5      # [rad] ... and its heading this close

servo:
  bandwidth: 200.0             # [rad/s] natural frequency of the computed-torque joint servos; bandwidth * physics_step <= 0.5
  damping_ratio: 1.0           # [1]
  gravity: [0.0, 0.0, -9.81]   # [m/s^2] in the robot frame
  home_joints: [1.8, -1.6, 0.3, 0.0]  # [rad, rad, m, rad] posture before the first reset; picks the elbow-right branch

camera:
  focal_length: 0.0075         # [m] IK-M30M lens, f = 7.5 mm
  sensor_width: 0.0064         # [m] 1/2-inch sensor, 6.4 x 4.8 mm
  sensor_height: 0.0048        # [m]
  width: 640                   # [px]   f k_s = 0.0075 * 640 / 0.0064 = 750 px
  height: 480                  # [px]   width x height at most 8192 x 8192 pixels (sim::kMaxCameraPixels)

render:
  background: 20.0             # [grey level] dark background
  foreground: 235.0            # [grey level] white square
  noise_sigma: 2.0             # [grey level] additive Gaussian noise
  blur_sigma: 0.0              # [px] optional Gaussian blur, 0 = off
  # Optional: vignetting [1] (gain 1 - vignetting (r / r_corner)^2, in [0, 1), 0 = off) and
  # full_well [electrons at grey level 255] (shot noise of std dev sqrt(I 255 / full_well) at
  # grey level I; 0 = off, else in [1, 1e9]), and exposure_time [s] (motion blur: the image is
  # the mean of the views over it; in [0, timing.control_period], 0 = an instant). All off in the
  # paper's camera.

seed: 1                        # noise seed of the synthetic camera

object:
  side: 0.04                   # [m] 4 x 4 cm white square (paper Sec. 5)
  # The paper does not say where the object stood; our choice puts the square 24.7 cm in front of T
  # on T's line of sight along robot +X, facing -X, at T's height.
  centre: [0.500, 0.558, 0.108]  # [m]
  yaw: 0.0                     # [rad] about the vertical; 0 = face normal along robot -X
  pitch: 0.0                   # [rad] about the face's horizontal axis

start:
  camera_position: [0.130, 0.558, 0.108]  # [m] where the camera is after construction and reset: L1
  camera_yaw: 0.0              # [rad] heading of the line of sight, 0 = robot +X

points:
  target: [0.253, 0.558, 0.108]           # T = (25.3, 55.8, 10.8) cm
  learning_starts:                        # L1..L4 (Sec. 5), camera starts of the learning runs
    - [0.130, 0.558, 0.108]               # L1 = (13.0, 55.8, 10.8) cm
    - [0.150, 0.558, 0.108]               # L2 = (15.0, 55.8, 10.8) cm
    - [0.170, 0.558, 0.108]               # L3 = (17.0, 55.8, 10.8) cm
    - [0.190, 0.558, 0.108]               # L4 = (19.0, 55.8, 10.8) cm
  test_starts:                            # A1..A4 (Fig. 10), untrained starts
    - [0.130, 0.585, 0.108]               # A1 = (13.0, 58.5, 10.8) cm
    - [0.131, 0.612, 0.108]               # A2 = (13.1, 61.2, 10.8) cm
    - [0.130, 0.6396, 0.108]              # A3 = (13.0, 63.96, 10.8) cm
    - [0.130, 0.6687, 0.108]              # A4 = (13.0, 66.87, 10.8) cm

tracking:                                 # Fig. 11, tracking a moving object along the line of sight
  object_start: [0.430, 0.558, 0.430]     # (43.0, 55.8, 43.0) cm
  object_end: [0.447, 0.552, 0.412]       # (44.7, 55.2, 41.2) cm
  object_speed: 0.003                     # [m/s] 3 mm/s
  # Our choice: the square faces the camera's start, whose line of sight to the object has heading
  # atan2(0.558 - 0.800, 0.430 - 0.390) = -1.40699 rad.
  object_yaw: -1.4069881311510957         # [rad]
  camera_start: [0.390, 0.800, 0.390]     # (39.0, 80.0, 39.0) cm

benchmark:                                # `experiment benchmark`: seeded random starts, each coordinate uniform in
                                          # its range (a start whose square is not wholly in view is drawn again)
  x: [0.10, 0.21]                         # [m] 10 .. 21 cm: from before L1 to past L4
  y: [0.46, 0.66]                         # [m] 46 .. 66 cm: either side of T's line of sight, out to A4's offset
  z: [0.080, 0.135]                       # [m] 8 .. 13.5 cm: below and above T's height
  yaw: [-0.26, 0.26]                      # [rad] +-15 deg about the heading of T's line of sight
