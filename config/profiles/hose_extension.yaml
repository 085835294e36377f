# Vehicle profile: the hose-extension robot, which lays up to 300 m of hose behind it. The hose
# must not bend tighter than 5 m, which is also this robot's turning radius.
name: hose_extension
description: hose-extension robot, 3.0 m x 2.0 m, 5 m turning radius
robot:
  length: 3.0           # [m]
  width: 2.0            # [m]
  rear_overhang: 0.5    # [m]
  kappa_max: 0.2        # [1/m]
planner:
  collision_margin: 0.15  # [m]
  lead_length: 0.5        # [m]
  search:
    step: 1.6             # [m]
    time_budget: 1.5      # [s]
    clearance: 1.0        # [m] desired footprint clearance (soft cost)
  smoother:
    mode: proposed
    d_max: 2.5            # [m] half width + clearance + half a cell
