# Small problem for the ffrs_io tests.
map: small_map.yaml
robot: { length: 2.5, width: 1.5, rear_overhang: 0.25 }
kappa_max: 0.25
queries: small_queries.csv
comment: unknown keys are ignored
