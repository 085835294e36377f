planner:
  robot:
    kappa_max: .inf
  search:
    heading_bins: 7.5
