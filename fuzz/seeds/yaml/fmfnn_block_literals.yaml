# Hand-written seed: one network, block scalars and a multi-line provenance.
---
schema_version: 1
name: seed_fmfnn
provenance:
  tool: |
    fuzz/seed
  parameters: {}
  scenario: >-
    folded
    text
  date: 2026-01-01
network_count: 1
networks:
  - delta_f3: 500.0
    slope: 1.0
    centres: [10000.0, 12000.0, 14000.0]
    weights: [0.01, 0.005, 0.0]
...
