# Benchmark profile, not for robots: near_optimal.yaml with finer state bins (0.5 m, 144
# headings), 1.0 m primitives with three curvature levels per side and a 30 s budget per query.
# The most thorough search the planner runs in reasonable time (minutes per site with two
# threads, over 1 GiB of memory); it tells how much shorter paths a site allows than the default
# settings find:
#   ffrs_bench --problem ../shared/bench/public-congested/problem.yaml --profile config/bench/thorough.yaml --threads 2 --out out/thorough
name: thorough
description: water-shooting robot, finest search settings (benchmark only)
robot:
  length: 3.0           # [m]
  width: 2.0            # [m]
  rear_overhang: 0.5    # [m]
  kappa_max: 0.2        # [1/m]
planner:
  search:
    xy_resolution: 0.5    # [m]
    heading_bins: 144
    heuristic_weight: 1.0
    max_heuristic_weight: 1.0
    escalate_every: 0
    curvature_steps: 3
    step: 1.0             # [m]
    time_budget: 30       # [s]
    max_expansions: 20000000
    shortcut_checks: 4000
