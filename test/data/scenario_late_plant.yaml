# The paper's scenario with one sample more of command delay (issue 22, item 6): a robot whose
# commands start two visual samples after the image they answer. The late_plant_retrain rostest
# servos it with the shipped tables, learns on it through ROS, retrains from the bag and servos
# again.
extends: ../../config/scenario_paper.yaml

timing:
  command_delay_samples: 2
