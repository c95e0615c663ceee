# Fuzzy rule table: if tan_pitch_feature is NEAR input.centres[i] then alpha is NEAR output.values[i]
schema_version: 1
name: pitch_from_f5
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
  name: tan_pitch_feature
  unit: 1
  centres: [-0.46625634617573286, -0.36470930076690256, -0.2681307438995359, -0.17602866474917234, -0.08753529727928201, 0.00028267879999397793, 0.08720519978841636, 0.17678289060384214, 0.2689291642331443, 0.36400467222426913, 0.46645686888120486]
output:
  name: alpha
  unit: rad
  values: [-0.436332312998582, -0.3490658503988655, -0.261799387799149, -0.17453292519943248, -0.08726646259971599, 4.996003610813204e-16, 0.08726646259971704, 0.17453292519943353, 0.26179938779915, 0.3490658503988665, 0.436332312998583]
