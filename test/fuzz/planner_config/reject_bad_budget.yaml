planner:
  search:
    time_budget: -1
