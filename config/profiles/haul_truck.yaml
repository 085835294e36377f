# Vehicle profile: a large haul truck (the paper also drove a 40 t articulated dump truck with
# the same planner), modelled as a car-like vehicle with the rear axle as the reference point.
name: haul_truck
description: haul truck, 11.0 m x 3.4 m, 9 m turning radius
robot:
  length: 11.0          # [m]
  width: 3.4            # [m]
  rear_overhang: 2.5    # [m] rear axle to rear edge
  kappa_max: 0.1111     # [1/m] 9 m minimum turning radius
planner:
  collision_margin: 0.25  # [m] more room for a heavy vehicle
  lead_length: 1.0        # [m]
  search:
    step: 2.4             # [m] longer primitives for the larger radius
    time_budget: 1.5      # [s]
    clearance: 2.0        # [m] desired footprint clearance (soft cost): a 40 t truck keeps more
  smoother:
    mode: proposed
    d_max: 4.0            # [m] obstacle term reach: half width + clearance + half a cell
