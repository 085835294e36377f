# Vehicle profile: the water-shooting robot (car-like, front-wheel steering).
# Keys as in the robot: and planner: sections of config/planner.yaml; omitted keys keep their
# defaults. Units: m, rad, s, 1/m.
name: water_shooter
description: water-shooting robot, 3.0 m x 2.0 m, 5 m turning radius
robot:
  length: 3.0           # [m]
  width: 2.0            # [m]
  rear_overhang: 0.5    # [m] rear axle to rear edge
  kappa_max: 0.2        # [1/m] 5 m minimum turning radius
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
