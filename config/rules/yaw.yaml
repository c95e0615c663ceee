# Fuzzy rule table: if tan_yaw_feature is NEAR input.centres[i] then beta is NEAR output.values[i]
schema_version: 1
name: yaw_from_f4
provenance:
  tool: fuzzy_visual_servo/calibrate
  parameters:
    angle_frames: 4.0
    beta_max: 0.436332312998582
    beta_step: 0.0872664625997165
    range_far: 0.38
    range_frames: 2.0
    range_near: 0.14
    range_rules: 41.0
    range_sample_step: 0.001
  scenario: scenario_paper.yaml
  date: 2026-12-13
input:
  name: tan_yaw_feature
  unit: 1
  centres: [-0.466220083000669, -0.3641111574529518, -0.26794277848683534, -0.17654460258866905, -0.08744083471695951, -0.0005182235377266383, 0.08791328431815694, 0.17566586905416595, 0.26813278828465026, 0.364796658946051, 0.4667619390716866]
output:
  name: beta
  unit: rad
  values: [-0.436332312998582, -0.3490658503988655, -0.261799387799149, -0.17453292519943248, -0.08726646259971599, 4.996003610813204e-16, 0.08726646259971704, 0.17453292519943353, 0.26179938779915, 0.3490658503988665, 0.436332312998583]
