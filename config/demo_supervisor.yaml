# demo_supervisor node (launch/demo.launch): private parameters. scenario_file, start_count,
# summary_file, start_delay and end_launch (true: end the roslaunch that started it when done)
# are set by demo.launch from its arguments.

# Name of the ServoController nodelet, whose ~start service begins each run.
controller: servo_controller
# Name of the ScaraSim nodelet, whose ~reset, ~pause_physics and ~unpause_physics services it calls.
simulator: scara_sim
# [s] of simulated time a run may take before it counts as not arrived (300 visual samples, the
# headless runner's max_samples).
timeout: 48.0
# Visual samples recorded after the first ARRIVED, while the robot's lag runs out (as the
# headless runner).
settle_samples: 6
# [s] of wall time any wait may take (services, a run) before the supervisor gives up.
wall_timeout: 300.0
# [s] of wall time without a new servo_state during a run after which the run ends as stalled
# (the simulator or a component gone, named where its services went with it), instead of waiting
# out wall_timeout; above the ServoController's stale_timeout (2 s), which answers features whose
# estimate never came as LOST ("stale: no estimate"); such a state ends the run too.
# Either way the supervisor stops there and does not run the remaining starts. Raised to three
# visual periods, with a warning, where below (a slow camera).
stall_timeout: 4.0
# true: the simulator stays paused after the last run, the robot where it ended; false unpauses it.
pause_when_done: true
