# Three shooter / hose-robot pairs on the default map (the scenario tests and the benchmark).
# Everything else as in config/coordinator.yaml.
pairs:
  - {id: pair1, shooter: {id: shooter1}, hose: {id: hose1}}
  - {id: pair2, shooter: {id: shooter2}, hose: {id: hose2}}
  - {id: pair3, shooter: {id: shooter3}, hose: {id: hose3}}
fleet:
  hose_keepout: 0.3
  parked_inflation: 0.3
  deviation_limit: 3.0
  objective: total
  progress_period: 1.0
