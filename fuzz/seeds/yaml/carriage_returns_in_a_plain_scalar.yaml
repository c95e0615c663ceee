# Hand-written seed: a small rule table in flow style, with an anchor, an alias and tags.
{schema_version: 1, name: yaw_from_f4,
 provenance: {tool: &tool fuzz/seed, parameters: {steps: !!float 3, note: 'quoted: yes'}, scenario: *tool, date: "2026-01-01"},
 input: {name: tan_yaw_feature, unit: "1", centres: [-1.0, 0.0, 1.0e0]},
 output: {name: beta, unit: rad, values: [-0.7853981643783493, -1.0, 2.5e-1]}}
