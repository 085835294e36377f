# Benchmark profile, not for robots: the water-shooting robot with a search that is as close to
# optimal as the planner gets (no heuristic inflation, no escalation, 1.2 m primitives with three
# curvature levels per side, 20 s budget). Used to tell how much of a site's length ratio is the
# site and how much the default search settings:
#   ffrs_bench --problem ../shared/bench/public-congested/problem.yaml --profile config/bench/near_optimal.yaml --out out/near-optimal
name: near_optimal
description: water-shooting robot, near-optimal search settings (benchmark only)
robot:
  length: 3.0           # [m]
  width: 2.0            # [m]
  rear_overhang: 0.5    # [m]
  kappa_max: 0.2        # [1/m]
planner:
  search:
    heuristic_weight: 1.0
    max_heuristic_weight: 1.0
    escalate_every: 0
    curvature_steps: 3
    step: 1.2             # [m]
    time_budget: 20       # [s]
    max_expansions: 5000000
    shortcut_checks: 2000
