planner:
  serach:
    step: 1
