# Benchmark profile for congested sites: the water-shooting robot with a lighter desired-band
# clearance cost (weight 1; the figures were measured at the default of then, 3, before the graze repair) and a tight band below 0.6 m (weight 10), which charges
# the grazes that a path's minimum clearance counts rather than every metre short of 1.5 m:
# shorter paths on congested sites with the same share under 0.5 m and the defaults' time.
# Figures in docs/benchmarks.md:
#   ffrs_bench --problem ../shared/bench/public-congested/problem.yaml --profile config/bench/tight_band.yaml --out out/tight-band
name: tight_band
description: water-shooting robot, clearance weight 1 with a tight band of weight 10 below 0.6 m
robot:
  length: 3.0           # [m]
  width: 2.0            # [m]
  rear_overhang: 0.5    # [m]
  kappa_max: 0.2        # [1/m]
planner:
  search:
    clearance_weight: 1.0
    clearance_tight: 0.6          # [m] the tight band's clearance
    clearance_tight_weight: 10.0  # extra cost per metre at zero clearance, times the length
