# A robot that is not the paper's in its timing (issue 22, "the plant identified from the
# recording"): commands start two visual samples after the image they answer, and each axis
# follows them as 3/(s + 3), half the paper's bandwidth. identification_moves.test records
# identification moves on it through camera_twist and identifies it from the images.
extends: ../../config/scenario_paper.yaml

timing:
  command_delay_samples: 2

motion:
  lag_pole: 3.0
