# 30 queries of the public-petrochem benchmark on the repository's default map (CLI test).
map: ../../../../config/maps/petrochem.yaml
robot: { length: 3.0, width: 2.0, rear_overhang: 0.5 }
kappa_max: 0.2
queries: queries.csv
