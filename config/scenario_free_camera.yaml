# The paper's closing remark, "the camera motions in 6 DOF can be easily extended by using similar
# approaches", made a scenario: the same world, camera, square, clocks, lag and per-sample limits as
# scenario_paper.yaml, but the camera flies free (sim::RobotKind::FreeCamera) and executes all six
# increments, so the controller commands pitch (Eq. 23) and roll (from F6) too. Read by
# sim::loadScenario; only what differs from the paper's scenario is here.
extends: scenario_paper.yaml

robot:
  kind: free_camera            # scara | free_camera
  mass: 0.3                    # [kg] the camera body, a cube of uniform density (its inertia only matters to the servo)
  size: 0.05                   # [m] its edge

start:
  camera_position: [0.130, 0.558, 0.108]  # [m] L1, as in the paper's scenario
  camera_yaw: 0.0              # [rad]
  camera_pitch: 0.0            # [rad] elevation of the line of sight (+ up)
  camera_roll: 0.0             # [rad] about the line of sight

points:
  # A1..A4 of the paper raised or lowered by 0.5-3 cm; each starts turned away from the square in
  # all three angles (test_start_angles, below), within the view: |yaw|, |pitch| <= 10 deg (the
  # 640 x 480 image spans +-23 deg by +-17.7 deg) and |roll| <= 15 deg.
  test_starts:
    - [0.130, 0.585, 0.113]               # A1 + 0.5 cm
    - [0.131, 0.612, 0.093]               # A2 - 1.5 cm
    - [0.130, 0.6396, 0.128]              # A3 + 2 cm
    - [0.130, 0.6687, 0.078]              # A4 - 3 cm
  test_start_angles:                      # [yaw, pitch, roll] [rad] of each test start
    - [0.10, -0.12, 0.26]                 # 5.7, -6.9, 15 deg
    - [-0.12, 0.17, -0.26]                # -6.9, 9.7, -15 deg
    - [0.0, -0.17, 0.17]                  # 0, -9.7, 9.7 deg
    - [-0.17, 0.26, -0.20]                # -9.7, 15, -11.5 deg

benchmark:                                # the paper's envelope, with the free camera's pitch and roll too
  x: [0.10, 0.21]                         # [m]
  y: [0.46, 0.66]                         # [m]
  z: [0.080, 0.135]                       # [m]
  yaw: [-0.26, 0.26]                      # [rad]
  pitch: [-0.26, 0.26]                    # [rad] +-15 deg elevation of the line of sight
  roll: [-0.26, 0.26]                     # [rad] +-15 deg about it
