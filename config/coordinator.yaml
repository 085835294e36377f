# ffrs_coordinator configuration (defaults). Unknown keys are rejected. Units: m, s, 1/m.
dds:
  domain_id: 0
  topic_prefix: ""
  map_wait: 5.0                  # [s] a mission before the map or the robots' poses is held
                                 # this long, then rejected with the reason
  # security: {keystore: DIR, identity: coordinator}  # DDS Security (scripts/make_keystore.sh); relative DIR: from the cwd
frame_id: map
state_file: ""                   # file keeping the published plans across restarts ("": none);
                                 # written atomically, republished at start-up unless superseded;
                                 # the mission ledger is kept in <state_file>.missions
mission_retention: 1000          # mission ids remembered: a planned id is never planned again
topics:                          # ROS 2 names without "rt/"; all outputs are transient local
  mission: ffrs/mission          # ffrs_msgs/Mission (in)
  mission_status: ffrs/mission_status
  schedule: ffrs/schedule
  map: map                       # nav_msgs/OccupancyGrid (in)
  shooter_pose: shooter/pose     # geometry_msgs/PoseStamped (in)
  hose_pose: hose/pose           # geometry_msgs/PoseStamped (in)
  shooter_plan: shooter/plan     # nav_msgs/Path (out)
  hose_plan: hose/plan
  rollback_plan: hose/rollback_plan
  laid_hose: hose/laid_hose
  hazard_zones: ffrs/hazard_zones  # ffrs_msgs/HazardZones (in): every route keeps out of them
# The robots inline, or instead a vehicle profile (its robot: section; a relative path is
# relative to this file), e.g. shooter: {profile: profiles/water_shooter.yaml}
shooter: {length: 3.0, width: 2.0, rear_overhang: 0.5, kappa_max: 0.2}
hose: {length: 3.0, width: 2.0, rear_overhang: 0.5, kappa_max: 0.2}
mission:
  hose_end_slack: 5.0            # [m] reserve at each end of the laid hose
  source_tolerance: 2.0          # [m] the hose must end this close to the water source
  source_headings: 16            # headings tried at a water source without a heading
  gap_margin: 2.0                # [m] stop gap = gap_min + margin
  robot_clearance: 0.5           # [m] footprint separation of the robots at the target
  schedule_dt: 0.1               # [s]
  mission_time_budget: 5.0       # [s]
  rollback_time_budget: 0.5      # [s] per rollback plan
# The fleet: robot pairs and how they keep out of each other's way (docs/fleet.md). Without
# `pairs` the coordinator has one pair, `pair1`, of the robots above on the topics above.
# pairs:
#   - {id: pair1, shooter: {id: shooter1}, hose: {id: hose1}}   # topics shooter1/pose, hose1/plan, ...
#   - {id: pair2, shooter: {id: shooter2, profile: profiles/water_shooter.yaml}, hose: {id: hose2}}
fleet:
  hose_keepout: 0.3              # [m] band around another pair's laid hose that no route enters
  parked_inflation: 0.3          # [m] around another pair's shooter at its shooting pose
  deviation_limit: 2.0           # [m] a robot farther from its route has left it: replanned
  objective: total               # several missions at once: least total (or worst) time to water
  progress_period: 1.0           # [s] least time between two progress statuses of a mission
  pose_type: PoseStamped         # robots' pose topics: PoseStamped or PoseWithCovarianceStamped
# Fire missions: headquarters names a fire (position, radius, heat release rate, wind) and the
# coordinator chooses the shooting pose (packages/ffrs_coordinator/include/ffrs_coordinator/fire.hpp).
fire:
  range_min: 10.0                # [m] closest distance from the cannon to the fire's edge
  range_max: 60.0                # [m] effective range of the cannon to the fire's edge
  yaw_range_deg: 60.0            # [deg] cannon yaw either side of the robot's heading
  cannon_offset: 1.0             # [m] cannon ahead of the rear axle along the heading
  radiant_fraction: 0.3          # [-] fraction of the heat release rate radiated (chi_r)
  hrr_per_area: 1000.0           # [kW/m^2] heat release rate per burning area, fire without one
  robot_heat_limit: 12.5         # [kW/m^2] most radiant flux the robots may stand in
  hose_heat_limit: 8.0           # [kW/m^2] most radiant flux the laid hose may lie in
  wind_min_speed: 1.0            # [m/s] below this the downwind rule does not apply
  downwind_half_angle_deg: 45.0  # [deg] half-angle of the downwind sector kept free
  los_margin: 1.0                # [m] last part before the fire's edge not checked for sight
  ring_step: 5.0                 # [m] between candidate rings (range_min .. range_max)
  bearing_step_deg: 10.0         # [deg] between candidate positions on a ring
  heading_offsets_deg: [0.0, -30.0, 30.0]  # [deg] candidate headings about the bearing to the fire
  heat_weight: 10.0              # [s] weight of flux / robot_heat_limit in the objective
  wind_weight: 10.0              # [s] weight of (1 + cos a) / 2, a: wind vs fire -> cannon
  max_full_plans: 6              # most candidates planned per fire mission
  bound_scale: 1.2               # [-] stop when bound x this is no better than the best plan
  candidate_time_budget: 0.5     # [s] per plan of one candidate
  time_budget: 0.9               # [s] candidates after the first until this long after the start
  improve_time_budget: 0.15      # [s] after a first plan, others until this long after the start
  exhaustive: false              # plan every qualifying candidate in full (tests, benchmarks)
