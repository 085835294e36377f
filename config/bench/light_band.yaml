# Benchmark profile: the water-shooting robot with a light desired-band clearance cost (weight
# 0.5; the figures were measured at the default of then, 3, before the graze repair) and a tight band below 0.5 m (weight 10): on public-congested the length of
# the search without the cost, at more paths under 0.5 m and far more under the desired 1.0 m
# than the defaults. Figures in docs/benchmarks.md:
#   ffrs_bench --problem ../shared/bench/public-congested/problem.yaml --profile config/bench/light_band.yaml --out out/light-band
name: light_band
description: water-shooting robot, clearance weight 0.5 with a tight band of weight 10 below 0.5 m
robot:
  length: 3.0           # [m]
  width: 2.0            # [m]
  rear_overhang: 0.5    # [m]
  kappa_max: 0.2        # [1/m]
planner:
  search:
    clearance_weight: 0.5
    clearance_tight: 0.5          # [m] the tight band's clearance
    clearance_tight_weight: 10.0  # extra cost per metre at zero clearance, times the length
