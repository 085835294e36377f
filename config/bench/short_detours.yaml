# Benchmark profile for congested sites: the water-shooting robot with a lighter clearance cost
# (weight 1; the figures were measured at the default of then, 3, before the graze repair) and the comparison with a search without the cost
# (planner.clearance_compare) after searches that expanded at least 40 states per metre of their
# path's cost: shorter paths at the price of some time and clearance. Figures in
# docs/benchmarks.md:
#   ffrs_bench --problem ../shared/bench/public-congested/problem.yaml --profile config/bench/short_detours.yaml --out out/short-detours
name: short_detours
description: water-shooting robot, clearance weight 1 with the plain-search comparison after hard searches
robot:
  length: 3.0           # [m]
  width: 2.0            # [m]
  rear_overhang: 0.5    # [m]
  kappa_max: 0.2        # [1/m]
planner:
  clearance_compare: true
  clearance_compare_density: 40   # [1/m] expansions per metre of cost below which it is skipped
  search:
    clearance_weight: 1.0
