#!/usr/bin/env python3
"""ffrs_bridge with real processes on loopback (ffrs_map_pub, ffrs_planner, ffrs_coordinator,
ffrs_zones, ffrs_goal, ffrs_mission, two bridges) and Foxglove's own client (bridge_client/client.mjs on @foxglove/ws-protocol and
@foxglove/rosmsg2-serialization). CTest sets CYCLONEDDS_URI and FASTRTPS_DEFAULT_PROFILES_FILE
to the loopback configurations.

On a 120 m x 60 m yard (1 m cells) with a blocked block (x 50..60 m, y 0..25 m) and a hazard
zone (circle, ffrs_zones):
  observe    a client subscribes to every advertised channel (each topic of the ffrs topic
             table, encoding cdr, schema encoding ros2msg, schema name the ROS 2 type) and
             decodes every message with the channel's schema; ffrs_goal sends a goal. The map
             it decodes equals the map file (size, resolution, origin, every cell 0 or 100 as
             the loader classifies the image); the path equals the one ffrs_goal received
             over DDS (every pose); the MarkerArray draws that path (routes, id 0) with
             footprints at its ends, and the zone's outline on its circle; /tf_static holds
             the static map frame (map -> odom, identity).
  publish    a client publishes a robot pose on /initialpose and a goal on /goal_pose
             (PoseStamped, cdr) through the bridge started with --allow-publish; the planner
             plans it and the path arriving on the plan channel runs from that pose to that
             goal, forward, within the curvature limit and collision-free on the map.
  bad        malformed JSON, unknown ops and channel ids, reused ids, truncated and unknown
             binary frames, truncated and malformed CDR goals each get an error status naming
             the problem; a frame over 1 MiB closes the connection; a new client is
             served afterwards.
  nopublish  a bridge without --allow-publish offers no clientPublish and refuses advertise
             and message data with an error status.
  fire       after ffrs_mission gave the coordinator the robots' poses (and a first mission), a
             client publishes a fire as geometry_msgs/msg/PointStamped on /clicked_point; the
             bridge sends a fire mission (its radius the bridge's --fire-radius) and names it
             in an info status; the coordinator plans it; the client gets the planned status
             and the routes, and the MarkerArray draws the fire where it was clicked with the
             status's heat zones, the chosen shooting pose, the shooter's and hose robot's
             routes with footprints, the laid hose and the robots where ffrs_mission put them.
Both bridges still run at the end and stop cleanly on SIGINT.
"""
import argparse
import json
import math
import os
import shutil
import signal
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import test_faults as tf  # noqa: E402  (map files, path checks, processes)

START, GOAL = (10.0, 30.0, 0.0), (110.0, 45.0, 0.0)
FOOTPRINT = (3.0, 2.0, 0.5)  # length, width, rear overhang [m]: the bridge's and coordinator's
ZONE = (30.0, 5.0, 3.0)  # hazard zone circle x, y, r [m]
SHOOTER, HOSE, SOURCE = (12.0, 50.0, 0.0), (4.0, 50.0, 0.0), (5.0, 55.0)
FIRE, FIRE_RADIUS = (100.0, 35.0), 4.0
PUB_START, PUB_GOAL = (10.0, 40.0, 0.0), (100.0, 20.0, -90.0)
EXPECTED_TOPICS = {
    "map": "nav_msgs/msg/OccupancyGrid", "goal_pose": "geometry_msgs/msg/PoseStamped",
    "initialpose": "geometry_msgs/msg/PoseWithCovarianceStamped",
    "ffrs/plan_request": "ffrs_msgs/msg/PlanRequest", "plan": "nav_msgs/msg/Path",
    "ffrs/plan_status": "ffrs_msgs/msg/PlanStatus", "ffrs/hazard_zones": "ffrs_msgs/msg/HazardZones",
    "ffrs/mission": "ffrs_msgs/msg/Mission", "ffrs/mission_status": "ffrs_msgs/msg/MissionStatus",
    "ffrs/schedule": "ffrs_msgs/msg/Schedule", "shooter/pose": "geometry_msgs/msg/PoseStamped",
    "hose/pose": "geometry_msgs/msg/PoseStamped", "shooter/plan": "nav_msgs/msg/Path",
    "hose/plan": "nav_msgs/msg/Path", "hose/rollback_plan": "nav_msgs/msg/Path",
    "hose/laid_hose": "nav_msgs/msg/Path", "markers": "visualization_msgs/msg/MarkerArray",
    "tf_static": "tf2_msgs/msg/TFMessage",
}


def check(cond, msg):
    tf.check(cond, msg)


def angle_diff(a, b):
    return abs(math.atan2(math.sin(a - b), math.cos(a - b)))


def run_client(a, mode, port, prefix, name, extra=(), background=False):
    out = os.path.join(a.work, f"client_{name}.json")
    log = os.path.join(a.work, f"client_{name}.log")
    if os.path.exists(out):
        os.remove(out)
    cmd = ["node", a.client, "--mode", mode, "--url", f"ws://127.0.0.1:{port}", "--prefix", prefix,
           "--out", out, "--timeout", "60"] + list(extra)
    p = subprocess.Popen(cmd, stdout=open(log, "w"), stderr=subprocess.STDOUT, text=True)
    if background:
        return p, out, log
    rc = p.wait(90)
    print(f"--- client {name} (rc {rc})\n{open(log).read()}", flush=True)
    check(rc == 0, f"client {name} passed its checks")
    return (json.load(open(out)) if os.path.exists(out) else None), log


def part_observe(a, m, prefix, port):
    p, out, log = run_client(a, "observe", port, prefix, "observe", background=True)
    check(tf.wait_log(log, "subscribed to", 30), "the observing client subscribed")
    csv = os.path.join(a.work, "path_goal.csv")
    r = subprocess.run(tf.goal_cmd(a, a.dom, prefix, START, GOAL,
                                   ["--id", "bridge-goal", "--timeout", "40", "--path-out", csv]),
                       capture_output=True, text=True, timeout=60)
    print(f"--- ffrs_goal (rc {r.returncode})\n{r.stdout}{r.stderr}", flush=True)
    check(r.returncode == 0 and os.path.exists(csv), "ffrs_goal got a path over DDS")
    rc = p.wait(90)
    print(f"--- client observe (rc {rc})\n{open(log).read()}", flush=True)
    check(rc == 0, "the observing client got the map and a plan")
    if not os.path.exists(out):
        return
    d = json.load(open(out))
    info = d["serverInfo"] or {}
    check(info.get("op") == "serverInfo" and "clientPublish" in info.get("capabilities", []),
          "serverInfo with clientPublish (bridge started with --allow-publish)")
    chans = {c["topic"]: c for c in d["channels"]}
    expected = {f"/{prefix}{k}": v for k, v in EXPECTED_TOPICS.items()}
    check(set(chans) == set(expected), f"one channel per topic of the table ({sorted(chans)})")
    check(all(chans[t]["schemaName"] == v and chans[t]["encoding"] == "cdr" and
              chans[t]["schemaEncoding"] == "ros2msg" for t, v in expected.items() if t in chans),
          "every channel: encoding cdr, schema encoding ros2msg, the ROS 2 type as schema name")
    check(len({c["id"] for c in d["channels"]}) == len(d["channels"]), "channel ids unique")
    check(not d["decodeErrors"], f"every message decoded with its schema ({d['decodeErrors'][:3]})")
    mp = d["map"]
    if check_map(m, mp):
        check(mp["bytes"] > m["w"] * m["h"], f"the map arrived whole ({mp['bytes']} bytes of CDR)")
    plan = d["plan"]
    ref = tf.load_path_csv(csv) if os.path.exists(csv) else []
    if plan is None:
        check(False, "a plan decoded from the bridge")
        return
    same = len(plan["poses"]) == len(ref) and all(
        abs(p[0] - q[0]) < 1e-5 and abs(p[1] - q[1]) < 1e-5 and angle_diff(p[2], q[2]) < 1e-6
        for p, q in zip(plan["poses"], ref))
    check(same, f"the path from the bridge equals the one ffrs_goal received over DDS "
                f"({len(plan['poses'])} / {len(ref)} poses)")
    check(plan["frame"] == "map", f"path frame 'map' ({plan['frame']})")
    ms = d["markers"] or []
    check(ms and ms[0]["action"] == 3, "the MarkerArray starts with DELETEALL")
    check(all(m["frame"] == "map" for m in ms[1:]), "every marker in the map frame")
    route = marker(ms, "routes", 0)
    check(route is not None and route["type"] == 4 and draws(route, ref, 1e-5),
          "the MarkerArray draws the path ffrs_goal received (LINE_STRIP, every pose)")
    check_footprints(marker(ms, "footprints", 0), ref, "the path")
    zone = marker(ms, "hazard_zones", 0)
    check(zone is not None and len(zone["points"]) > 8 and all(
        abs(math.hypot(p[0] - ZONE[0], p[1] - ZONE[1]) - ZONE[2]) < 1e-6 for p in zone["points"]),
        "the zone published with ffrs_zones drawn on its circle")
    tfm = d["tf"] or []
    check(len(tfm) == 1 and tfm[0]["frame"] == "map" and tfm[0]["child"] == "odom" and
          tfm[0]["translation"] == [0, 0, 0] and tfm[0]["rotation"] == [0, 0, 0, 1],
          f"/tf_static: the static map frame, map -> odom identity ({tfm})")


def marker(ms, ns, mid):
    for m in ms or []:
        if m["ns"] == ns and m["id"] == mid and m["action"] == 0:
            return m
    return None


def draws(m, path, tol=1e-9):
    return m is not None and len(m["points"]) == len(path) and all(
        abs(p[0] - q[0]) < tol and abs(p[1] - q[1]) < tol for p, q in zip(m["points"], path))


def footprint(pose):
    """Corners of the robot rectangle at pose, counter-clockwise from rear right."""
    length, width, rear = FOOTPRINT
    co, si = math.cos(pose[2]), math.sin(pose[2])
    body = [(-rear, -width / 2), (length - rear, -width / 2), (length - rear, width / 2),
            (-rear, width / 2)]
    return [(pose[0] + co * bx - si * by, pose[1] + si * bx + co * by) for bx, by in body]


def check_footprints(m, path, what):
    """A LINE_LIST of rectangles: the first at the path's start, the last at its end, none
    further apart along the path than the bridge's step (5 m) plus one pose spacing."""
    ok = m is not None and m["type"] == 5 and len(m["points"]) % 8 == 0 and path
    check(ok, f"footprints along {what} (LINE_LIST of rectangles)")
    if not ok:
        return
    rects = [m["points"][i:i + 8:2] for i in range(0, len(m["points"]), 8)]
    near = lambda r, pose: all(math.hypot(p[0] - q[0], p[1] - q[1]) < 1e-4
                               for p, q in zip(r, footprint(pose)))
    check(near(rects[0], path[0]) and near(rects[-1], path[-1]),
          f"{what}: footprints at its start and its end ({len(rects)} footprints)")
    length = sum(math.hypot(b[0] - a[0], b[1] - a[1]) for a, b in zip(path, path[1:]))
    check(len(rects) >= 1 + int(length / 5.0 * 0.5),
          f"{what}: footprints all along it ({len(rects)} for {length:.0f} m)")


def check_map(m, mp):
    if mp is None:
        check(False, "a map decoded from the bridge")
        return False
    check(mp["width"] == m["w"] and mp["height"] == m["h"], f"map size {mp['width']} x {mp['height']}")
    check(abs(mp["resolution"] - m["res"]) < 1e-6 and
          all(abs(mp["origin"][i] - m["origin"][i]) < 1e-9 for i in range(2)),
          f"map resolution {mp['resolution']} and origin {mp['origin']}")
    expect = []
    for r in range(m["h"]):
        for c in range(m["w"]):
            x = m["origin"][0] + (c + 0.5) * m["res"]
            y = m["origin"][1] + (r + 0.5) * m["res"]
            expect.append(100 if tf.blocked(m, x, y) else 0)
    ok = mp["data"] == expect
    check(ok, f"every map cell as in the file ({sum(v == 100 for v in mp['data'])} occupied, "
              f"{sum(v == 100 for v in expect)} expected)")
    return ok


def part_publish(a, m, prefix, port):
    d, _ = run_client(a, "publish", port, prefix, "publish",
                      ["--start", "%g,%g,%g" % PUB_START, "--goal", "%g,%g,%g" % PUB_GOAL])
    if not d or not d.get("plan"):
        check(False, "a plan for the goal published through the bridge")
        return
    pts = [tuple(p) for p in d["plan"]["poses"]]
    start = (PUB_START[0], PUB_START[1], math.radians(PUB_START[2]))
    goal = (PUB_GOAL[0], PUB_GOAL[1], math.radians(PUB_GOAL[2]))
    prob = tf.path_problem(m, pts, start, goal)
    check(prob is None, f"the published goal's path is valid on the map ({prob or 'ok'})")
    check(angle_diff(pts[0][2], start[2]) < 1e-6 and angle_diff(pts[-1][2], goal[2]) < 1e-6,
          "it starts at the published pose's heading and ends at the goal's")


def part_fire(a, prefix, port):
    r = subprocess.run([os.path.join(a.fleet_bin, "ffrs_mission"), "--domain", a.dom, "--prefix",
                        prefix, "--timeout", "60", "--id", "bridge-first",
                        "--shooter-pose", "%g,%g,%g" % SHOOTER, "--hose-pose", "%g,%g,%g" % HOSE,
                        "--pose-readers", "3",
                        "--target", "80,50,0", "--source", "%g,%g" % SOURCE],
                       capture_output=True, text=True, timeout=90)
    print(f"--- ffrs_mission (rc {r.returncode})\n{r.stdout}{r.stderr}", flush=True)
    check(r.returncode == 0, "ffrs_mission: the coordinator has the robots' poses and planned")
    d, _ = run_client(a, "fire", port, prefix, "fire", ["--fire", "%g,%g" % FIRE])
    if not d or not d.get("status"):
        check(False, "a mission status for the fire published through the bridge")
        return
    st = d["status"]
    check(d["missionId"] and d["missionId"].startswith("bridge-fire-") and st["id"] == d["missionId"],
          f"the bridge named the fire mission in an info status ({d['info']})")
    check(st["state"] == 2, f"the coordinator planned the fire mission ({st['stateName']} {st['reason']})")
    check(st["hasFire"] and abs(st["fire"][0] - FIRE[0]) < 1e-9 and abs(st["fire"][1] - FIRE[1]) < 1e-9
          and abs(st["fire"][2] - FIRE_RADIUS) < 1e-9,
          f"the mission's fire is where it was clicked with the bridge's radius ({st['fire']})")
    ms = d["markers"] or []
    f = marker(ms, "fire", 0)
    check(f is not None and f["type"] == 3 and abs(f["position"][0] - FIRE[0]) < 1e-9 and
          abs(f["position"][1] - FIRE[1]) < 1e-9 and abs(f["scale"][0] - 2 * FIRE_RADIUS) < 1e-9,
          "the fire drawn where it was clicked, as a cylinder of its diameter")
    for mid, key in ((1, "robotZone"), (2, "hoseZone")):
        z = marker(ms, "fire", mid)
        check(z is not None and st[key] > 0 and all(
            abs(math.hypot(p[0] - FIRE[0], p[1] - FIRE[1]) - st[key]) < 1e-6 for p in z["points"]),
            f"the {key} circle of radius {st[key]:.1f} m (from the status) around the fire")
    sp = marker(ms, "shooting_pose", 0)
    pose = st["shootingPose"]
    check(st["hasShootingPose"] and sp is not None and sp["type"] == 0 and
          abs(sp["position"][0] - pose[0]) < 1e-9 and abs(sp["position"][1] - pose[1]) < 1e-9 and
          angle_diff(sp["yaw"], pose[2]) < 1e-9,
          f"the chosen shooting pose drawn as an arrow ({pose})")
    routes = d["routes"]
    for mid, name in ((1, "shooter/plan"), (2, "hose/plan"), (3, "hose/rollback_plan")):
        path = routes.get(name) or []
        check(path and draws(marker(ms, "routes", mid), path),
              f"the {name} route drawn ({len(path)} poses)")
        if path:
            check_footprints(marker(ms, "footprints", mid), path, name)
    sh = routes.get("shooter/plan") or []
    check(sh and math.hypot(sh[-1][0] - pose[0], sh[-1][1] - pose[1]) < 1e-6,
          "the shooter's route ends at the shooting pose")
    laid = routes.get("hose/laid_hose") or []
    check(laid and draws(marker(ms, "hose", 0), laid), f"the laid hose drawn ({len(laid)} points)")
    # The robots' poses are volatile: ffrs_mission waits for three readers of each (the
    # coordinator and both bridges) before writing it, so the bridge draws both robots.
    for mid, at in ((0, SHOOTER), (1, HOSE)):
        rb = marker(ms, "robots", mid)
        corners = footprint((at[0], at[1], math.radians(at[2])))
        check(rb is not None and len(rb["points"]) == 5 and
              all(math.hypot(p[0] - q[0], p[1] - q[1]) < 1e-6
                  for p, q in zip(rb["points"], corners)),
              f"robot {mid} drawn where ffrs_mission put it")
    log = open(os.path.join(a.work, "coordinator.log")).read()
    check(d["missionId"] in log, "the coordinator logged the bridge's fire mission")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--dds-bin", required=True)
    ap.add_argument("--fleet-bin", required=True)
    ap.add_argument("--bridge", required=True)
    ap.add_argument("--client", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--domain", type=int, required=True)
    ap.add_argument("--port", type=int, required=True)
    a = ap.parse_args()
    os.makedirs(a.work, exist_ok=True)
    for var in ("CYCLONEDDS_URI", "FASTRTPS_DEFAULT_PROFILES_FILE"):
        check(var in os.environ, f"{var} is set (loopback only)")
    check(os.path.exists(a.bridge), f"ffrs_bridge built ({a.bridge})")
    check(shutil.which("node") is not None, "node is installed")
    if tf.FAILURES:
        return 1
    a.dom, prefix = str(a.domain), f"bridge{os.getpid()}/"
    procs = tf.Procs(a.work)
    common = ["--domain", a.dom, "--prefix", prefix]
    mapfile = os.path.join(a.work, "yard.yaml")
    w, h = 120, 60
    m = {"w": w, "h": h, "px": bytearray([254] * (w * h)), "res": 1.0, "origin": [0.0, 0.0],
         "occ": 0.65, "free": 0.196, "negate": 0}
    tf.block_rect(m, 50.0, 0.0, 60.0, 25.0)
    tf.write_map(m, mapfile)
    try:
        procs.start([os.path.join(a.dds_bin, "ffrs_map_pub"), mapfile] + common, "map_pub.log")
        planner = procs.start([os.path.join(a.dds_bin, "ffrs_planner")] + common, "planner.log")
        coord = procs.start([os.path.join(a.fleet_bin, "ffrs_coordinator")] + common,
                            "coordinator.log")
        procs.start([os.path.join(a.dds_bin, "ffrs_zones"), "--circle", "gas:%g,%g,%g" % ZONE]
                    + common, "zones.log")
        pub = procs.start([a.bridge] + common + [
            "--port", str(a.port), "--allow-publish", "--water-source", "%g,%g" % SOURCE,
            "--fire-radius", str(FIRE_RADIUS), "--footprint", "%g,%g,%g" % FOOTPRINT],
            "bridge_publish.log")
        closed = procs.start([a.bridge] + common + ["--port", str(a.port + 1), "--no-markers"],
                             "bridge_closed.log")
        for name in ("bridge_publish.log", "bridge_closed.log"):
            check(tf.wait_log(os.path.join(a.work, name), "listening on ws://127.0.0.1:", 20),
                  f"{name}: the bridge listens on loopback")
        check(tf.wait_log(os.path.join(a.work, "planner.log"), "map accepted", 30),
              "the planner has the map")
        part_observe(a, m, prefix, a.port)
        part_publish(a, m, prefix, a.port)
        run_client(a, "bad", a.port, prefix, "bad")
        run_client(a, "nopublish", a.port + 1, prefix, "nopublish")
        part_fire(a, prefix, a.port)
        log = open(os.path.join(a.work, "bridge_publish.log")).read()
        check("goal from a client written to DDS" in log and
              "robot pose from a client written to DDS" in log,
              "the bridge wrote the client's pose and goal to DDS")
        check(pub.poll() is None and closed.poll() is None and planner.poll() is None and
              coord.poll() is None, "bridges, planner and coordinator still running at the end")
        for p, name in ((pub, "bridge_publish.log"), (closed, "bridge_closed.log")):
            p.send_signal(signal.SIGINT)
            try:
                rc = p.wait(10)
            except subprocess.TimeoutExpired:
                rc = None
            check(rc == 0 and "ffrs_bridge: stopped" in open(os.path.join(a.work, name)).read(),
                  f"{name}: stopped cleanly on SIGINT (rc {rc})")
    finally:
        procs.stop_all()
    print(f"{len(tf.FAILURES)} failed" if tf.FAILURES else "all bridge checks passed", flush=True)
    return 1 if tf.FAILURES else 0


if __name__ == "__main__":
    sys.exit(main())
