# ScaraSim nodelet (fuzzy_visual_servo/ScaraSim): private parameters. scenario_file and
# urdf_file are set by launch/sim.launch (defaults: config/scenario_paper.yaml, urdf/scara.urdf).
# The rest are also dynamic_reconfigure parameters (cfg/ScaraSim.cfg).

# Additive Gaussian image noise [grey level]; overrides render.noise_sigma of the scenario.
noise_sigma: 2.0
# Gaussian blur of the rendered image [px]; 0 = off.
blur_sigma: 0.0
# Simulated seconds per wall-clock second; 0 = as fast as possible.
real_time_factor: 0.0
# While a controller publishes camera_motion, each image waits this long (wall time) for the
# motion stamped with it before the simulation goes on without it [s]; 0 = never wait.
command_timeout: 5.0
# true: the simulation waits for the unpause_physics service before its first step (demo.launch
# sets it, and demo_supervisor unpauses once the pipeline is up). Read at start-up only.
start_paused: false

# Camera faults (sim::CameraFaults; docs/file_formats.md, Faults), all off. They restart with
# every reset.
# Chance an image is never published [1].
drop_probability: 0.0
# Every image is published this many visual samples late, with its own stamp [samples].
delay_samples: 0
# Every image a further random 0..jitter_ms late, with its own stamp; published in the visual
# sample it arrives in [ms].
jitter_ms: 0.0
# Chance the previous image (same stamp and pixels) is published again instead of the new one [1].
repeat_probability: 0.0
# The square is hidden from this image on, counted from 1 after a reset; 0 = never [images].
occlusion_start: 0
# ... for this many images; -1 = for good [images].
occlusion_samples: 1
# The light changes from this image on, counted from 1 after a reset; 0 = never [images] ...
exposure_start: 0
# ... by this step: grey levels times 2^exposure_ev, saturating at 0 and 255 [EV].
exposure_ev: 0.0
# Seed of the drop, repeat and jitter draws.
fault_seed: 1
