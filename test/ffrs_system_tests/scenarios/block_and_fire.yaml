# Two fires at once on the default map, three pairs in the staging yard. At t = 10 s debris
# blocks the road 25 m ahead of the shooter sent to the tank farm fire (a map update); at
# t = 20 s the shooter of pair1 leaves its route (5 m to the left); at t = 30 s a third fire
# breaks out and takes the remaining pair. Then a mission for a pair that does not exist and one
# more fire while every pair is busy: both rejected with the reason. Scenario time stands still
# while a mission waits for its plan (pause_while_planning, the default).
map: ../../../config/maps/petrochem.yaml
speed_up: 10          # scenario seconds per real second
dt: 0.5               # [s] between pose updates (scenario time)
duration: 80          # [s] scenario time
pairs:
  - {id: pair1, shooter: shooter1, hose: hose1, shooter_pose: [20, 10, 90], hose_pose: [20, 4, 90], speed: 1.0}
  - {id: pair2, shooter: shooter2, hose: hose2, shooter_pose: [110, 10, 90], hose_pose: [110, 4, 90], speed: 1.0}
  - {id: pair3, shooter: shooter3, hose: hose3, shooter_pose: [200, 10, 90], hose_pose: [200, 4, 90], speed: 1.0}
events:
  - {t: 0, mission: {id: tankfarm, fire: [174, 94, 8], wind: [90, 3], source: [35, 10]}}
  - {t: 0, mission: {id: west, fire: [31, 64, 4], source: [10, 30]}}
  - {t: 10, block: {id: debris, on_route_of: tankfarm, ahead: 25, size: 4}}
  - {t: 20, detour: {robot: shooter1, offset: 5}}
  - {t: 30, mission: {id: east, fire: [240, 80, 5], source: [260, 12]}}
  - {t: 35, mission: {id: nopair, pair: pair9, target: [150, 20, 0], source: [150, 12]}}
  - {t: 40, mission: {id: fourth, fire: [150, 140, 5], source: [150, 12]}}
expect:
  planned: 3          # the three fires have a pair and a valid plan at the end
  rejected: 2         # nopair (unknown pair), fourth (no free pair)
  replans: 2          # the blocked route and the robot off its route were replanned
