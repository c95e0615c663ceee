# Fuzzy rule table: if tan_pitch_feature is NEAR input.centres[i] then alpha is NEAR output.values[i]
schema_version: 1
name: pitch_from_f5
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
  name: tan_pitch_feature
  unit: 1
  centres: [-0.4663941157141303, -0.36402299605907323, -0.26779607551230866, -0.17631037757396012, -0.0872652591007405, 0.00011777759534118997, 0.08765342256973335, 0.17645182517294408, 0.2680231498102438, 0.36399819733711725, 0.4664655255964246]
output:
  name: alpha
  unit: rad
  values: [-0.436332312998582, -0.3490658503988655, -0.261799387799149, -0.17453292519943248, -0.08726646259971599, 4.996003610813204e-16, 0.08726646259971704, 0.17453292519943353, 0.26179938779915, 0.3490658503988665, 0.436332312998583]
