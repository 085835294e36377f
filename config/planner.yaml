# ffrs_planner configuration (defaults). Every key is optional; unknown keys are rejected.
# Units: metres, radians, seconds, 1/m for curvature.
dds:
  domain_id: 0            # DDS domain
  topic_prefix: ""        # inserted after "rt/" in every topic name (test isolation)
  map_wait: 5.0           # [s] a request that arrives before the first map is held this long
                          # (the map publisher may still be in discovery), then no_map
  # security: {keystore: DIR, identity: planner}  # DDS Security (scripts/make_keystore.sh); relative DIR: from the cwd
topics:                   # ROS 2 names without the "rt/" prefix
  map: map                              # nav_msgs/OccupancyGrid, transient local
  goal: goal_pose                       # geometry_msgs/PoseStamped (rviz2 "2D Goal Pose")
  robot_pose: initialpose               # start of goal_pose requests
  robot_pose_type: PoseWithCovarianceStamped   # or PoseStamped (e.g. a <robot>/pose topic)
  plan_request: ffrs/plan_request       # ffrs_msgs/PlanRequest (explicit start)
  plan: plan                            # nav_msgs/Path, transient local
  plan_status: ffrs/plan_status         # ffrs_msgs/PlanStatus, one per request
serve:                    # which robots this instance plans for, and how
  planner_id: ""          # names the instance in every status ("": host:pid)
  robots: []              # robot ids served (a trailing * matches a prefix); empty: every robot;
                          # requests for other robots are left to other instances, unanswered
  shard: {index: 0, count: 1}  # also serve only the ids whose FNV-1a hash % count == index
  workers: 0              # planning threads, each with its own planners (0: cores + 1)
  max_pending: 4096       # robots that may wait for a plan; a request of one more gets busy
robot:
  id: shooter             # robot served for goal_pose and requests without robot_id
  frame_id: map           # poses in another frame are rejected
  length: 3.0             # [m]
  width: 2.0              # [m]
  rear_overhang: 0.5      # [m] rear axle to rear edge; poses are rear-axle centres
  kappa_max: 0.2          # [1/m] maximum curvature (5 m turning radius)
map_limits:
  max_cells: 50000000     # larger maps are rejected before allocation
  occupied_threshold: 65  # [%] occupancy at or above is blocked; -1 (unknown) is blocked
  max_memory_mib: 1024    # [MiB] maps needing more (about 48 bytes per cell) are rejected
                          # before allocation
planner:
  smooth: true
  path_spacing: 0.5       # [m] output spacing (<= 1)
  lead_length: 0.5        # [m] straight lead-out / lead-in where they fit
  collision_margin: 0.15  # [m] footprint inflation during the search
  validation_margin: 0.02 # [m] footprint inflation during validation
  kappa_margin: 0.05      # search curvature = (1 - margin) kappa_max
  max_heading_error: 0.1  # [rad] end segments vs the requested headings
  fallback: true          # return a validated fallback when the smoothed path fails
  repair_margin: 0.55     # [m] graze repair: stretches closer than this searched again (0: off)
  repair_window: 12.0     # [m] from this far before to this far after a graze
  search:
    time_budget: 1.5      # [s]
    max_expansions: 500000
    heuristic_weight: 1.1
    xy_resolution: 1.0    # [m] state bins
    heading_bins: 72
    step: 1.6             # [m] primitive length
    curvature_steps: 2
    clearance: 1.0        # [m] desired footprint clearance, a soft cost (0: off)
    clearance_soft: 0.5   # [m] the cost starts this far above the desired clearance
    clearance_weight: 1.0 # extra cost per metre at zero clearance, times the length
    clearance_tight: 0.0  # [m] a tight band below this clearance (0: none; config/bench/tight_band.yaml)
    clearance_tight_weight: 0.0  # its extra cost per metre at zero clearance, times the length
    clearance_end_zone: 4.0  # [m] not charged this close to the start and goal
    shot_patience: 500    # expansions a shot that pays clearance cost waits for a cheaper path
  smoother:
    mode: proposed        # proposed | original (as the open-source smoother ships) | original_wk1
    w_obstacle: 0.1
    w_curvature: 1.0
    w_smoothness: 0.5
    d_max: 2.5            # [m] obstacle term range of a path point (rear axle)
    max_iterations: 100
    x_sat: 3.0
    direction_length: 10.0  # [m] Sobolev smoothing of the search direction (0: none)
    kbar_tolerance: 0.005   # [1/m] rise of the average curvature (eq. 11) that stops it
qos:                      # per topic: reliability (reliable | best_effort),
                          # durability (volatile | transient_local), depth (KEEP_LAST)
  map: {reliability: reliable, durability: transient_local, depth: 1}
  goal: {reliability: reliable, durability: volatile, depth: 10}
  robot_pose: {reliability: reliable, durability: volatile, depth: 1}
  plan_request: {reliability: reliable, durability: volatile, depth: 1000}
  plan: {reliability: reliable, durability: transient_local, depth: 1}
  plan_status: {reliability: reliable, durability: transient_local, depth: 1000}
