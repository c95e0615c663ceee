# Fuzzy rule table: if tan_yaw_feature is NEAR input.centres[i] then beta is NEAR output.values[i]
schema_version: 1
name: yaw_from_f4
provenance:
  tool: fuzzy_visual_servo/calibrate
  parameters:
    angle_frames: 16.0
    beta_max: 0.436332312998582
    beta_step: 0.0872664625997165
    camera_cx: 319.5
    camera_cy: 239.5
    camera_fx: 749.9999999999999
    camera_fy: 750.0
    camera_height: 480.0
    camera_width: 640.0
    range_far: 0.38
    range_frames: 8.0
    range_near: 0.14
    range_rules: 121.0
    range_sample_step: 0.001
  scenario: scenario_paper.yaml
  date: 2026-12-13
input:
  name: tan_yaw_feature
  unit: 1
  centres: [-0.46629783692447363, -0.36419184321338693, -0.26777128019448593, -0.1761562057825565, -0.08751291875400767, -0.0002826690327564878, 0.08756616858442871, 0.17623223115290076, 0.2678804970649575, 0.36376295420024923, 0.4659276296123039]
output:
  name: beta
  unit: rad
  values: [-0.436332312998582, -0.3490658503988655, -0.261799387799149, -0.17453292519943248, -0.08726646259971599, 4.996003610813204e-16, 0.08726646259971704, 0.17453292519943353, 0.26179938779915, 0.3490658503988665, 0.436332312998583]
