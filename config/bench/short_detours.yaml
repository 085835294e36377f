# Benchmark profile for congested sites: the water-shooting robot with a lighter clearance cost
# (weight 0.75 instead of 3) and the comparison with a search without the cost
# (planner.clearance_compare): shorter paths at the price of the second search's time. Figures
# in docs/benchmarks.md:
#   ffrs_bench --problem ../shared/bench/public-congested/problem.yaml --profile config/bench/short_detours.yaml --out out/short-detours
name: short_detours
description: water-shooting robot, clearance weight 0.75 with the plain-search comparison
robot:
  length: 3.0           # [m]
  width: 2.0            # [m]
  rear_overhang: 0.5    # [m]
  kappa_max: 0.2        # [1/m]
planner:
  clearance_compare: true
  search:
    clearance_weight: 0.75
