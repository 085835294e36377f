# The replanning benchmark: three pairs, three fires at once on the default map, robots
# standing at their starts (speed 0) so that every route stays ahead of them. Run with
# ffrs_scenario --bench 50: each of the 50 blockages is a map update with a 3 m square on an
# active shooter route (pairs in turn), timed until the new plan arrives, then cleared.
map: ../../../config/maps/petrochem.yaml
speed_up: 10
dt: 0.5
duration: 5
pairs:
  - {id: pair1, shooter: shooter1, hose: hose1, shooter_pose: [20, 10, 90], hose_pose: [20, 4, 90], speed: 0}
  - {id: pair2, shooter: shooter2, hose: hose2, shooter_pose: [110, 10, 90], hose_pose: [110, 4, 90], speed: 0}
  - {id: pair3, shooter: shooter3, hose: hose3, shooter_pose: [200, 10, 90], hose_pose: [200, 4, 90], speed: 0}
events:
  - {t: 0, mission: {id: tankfarm, fire: [174, 94, 8], wind: [90, 3], source: [35, 10]}}
  - {t: 0, mission: {id: west, fire: [31, 64, 4], source: [10, 30]}}
  - {t: 0, mission: {id: east, fire: [240, 80, 5], source: [260, 12]}}
expect:
  planned: 3
