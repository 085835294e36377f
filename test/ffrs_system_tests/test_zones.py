#!/usr/bin/env python3
"""Headquarters' hazard zones with real processes on loopback (ffrs_map_pub, ffrs_planner,
ffrs_zones, ffrs_goal, faults_probe). CTest sets CYCLONEDDS_URI and
FASTRTPS_DEFAULT_PROFILES_FILE to the loopback configurations.

On an open 120 m x 60 m yard (1 m cells), the goal from (10, 30) heading east to (110, 30)
heading east is planned straight along y = 30. Then:
  circle     ffrs_zones publishes a circle of radius 8 m at (60, 30), across that path: the same
             goal is planned again and every footprint (3.0 m x 2.0 m, rear axle 0.5 m from the
             rear, at each pose and every 0.1 m between) stays out of the circle, or the request
             is rejected with a reason.
  polygon    a polygon (a wall x 55..65 m, y 0..45 m) replaces the circle: the path keeps out
             of it (rectangle-polygon intersection checked here).
  clear      ffrs_zones --clear: the original route again.
  malformed  a set with a polygon of 2 vertices, and one with a NaN radius (faults_probe): each
             gets a refusal status (on the plan-status topic too), the previous set (a circle)
             stays in use, the planner keeps running and planning around it.
  late       the planner and the map publisher stopped; a planner started while only the zone
             publisher runs gets the zones (transient local) and keeps them until the map comes;
             a request before the map is answered no_map; the map arrives with the zones applied
             and the goal keeps out of the circle.
  secure     (domain + 1) with a keystore of scripts/make_keystore.sh: a secured planner accepts
             hq's zones; a robot identity (shooter) may not create the zone writer, and an
             unsecured ffrs_zones reaches no secured planner.
"""
import argparse
import math
import os
import re
import signal
import subprocess
import sys
import time

import ffrs_topic_table

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import test_faults as tf  # noqa: E402  (map files, path checks, processes)

LENGTH, WIDTH, REAR = tf.LENGTH, tf.WIDTH, tf.REAR
START, GOAL = (10.0, 30.0, 0.0), (110.0, 30.0, 0.0)
CIRCLE = ("gas-cloud", 60.0, 30.0, 8.0)
WALL = ("collapsed-hall", [(55.0, 0.0), (65.0, 0.0), (65.0, 45.0), (55.0, 45.0)])


def check(cond, msg):
    tf.check(cond, msg)


def yard(path):
    """An open 120 m x 60 m yard at 1 m, every cell free."""
    w, h = 120, 60
    m = {"w": w, "h": h, "px": bytearray([254] * (w * h)), "res": 1.0, "origin": [0.0, 0.0],
         "occ": 0.65, "free": 0.196, "negate": 0}
    tf.write_map(m, path)
    return m


def rect_frame(x, y, yaw, px, py):
    """A point in the footprint's frame: u forward from the rear axle, v to the left."""
    c, s = math.cos(yaw), math.sin(yaw)
    dx, dy = px - x, py - y
    return dx * c + dy * s, -dx * s + dy * c


U0, U1, V0, V1 = -REAR, LENGTH - REAR, -WIDTH / 2, WIDTH / 2


def footprint_hits_circle(x, y, yaw, cx, cy, r):
    u, v = rect_frame(x, y, yaw, cx, cy)
    d = math.hypot(max(U0 - u, 0.0, u - U1), max(V0 - v, 0.0, v - V1))
    return d <= r


def segments_cross(a, b, c, d):
    def orient(p, q, r):
        return (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0])
    o1, o2, o3, o4 = orient(a, b, c), orient(a, b, d), orient(c, d, a), orient(c, d, b)
    return o1 * o2 <= 0 and o3 * o4 <= 0 and not (o1 == o2 == 0)


def inside_polygon(poly, p):
    inside = False
    for i in range(len(poly)):
        a, b = poly[i], poly[i - 1]
        if (a[1] > p[1]) != (b[1] > p[1]) and \
                p[0] < (b[0] - a[0]) * (p[1] - a[1]) / (b[1] - a[1]) + a[0]:
            inside = not inside
    return inside


def footprint_hits_polygon(x, y, yaw, poly):
    local = [rect_frame(x, y, yaw, px, py) for px, py in poly]
    if any(U0 <= u <= U1 and V0 <= v <= V1 for u, v in local):
        return True
    corners = [(U0, V0), (U1, V0), (U1, V1), (U0, V1)]
    if any(inside_polygon(local, c) for c in corners):
        return True
    for i in range(len(local)):
        for k in range(4):
            if segments_cross(local[i - 1], local[i], corners[k], corners[(k + 1) % 4]):
                return True
    return False


def zone_problem(pts, hits):
    """None when no footprint along the path (each pose and every 0.1 m between) hits."""
    for i in range(len(pts) - 1):
        (x0, y0, t0), (x1, y1, t1) = pts[i], pts[i + 1]
        n = max(1, math.ceil(math.hypot(x1 - x0, y1 - y0) / 0.1))
        dt = math.atan2(math.sin(t1 - t0), math.cos(t1 - t0))
        for k in range(n + 1):
            f = k / n
            x, y, t = x0 + f * (x1 - x0), y0 + f * (y1 - y0), t0 + f * dt
            if hits(x, y, t):
                return f"the footprint at ({x:.2f}, {y:.2f}, {math.degrees(t):.0f} deg) enters it"
    return None


def part_secure(a, procs, mapfile):
    dom, prefix = str(a.domain + 1), f"zsec{os.getpid()}/"
    common = ["--domain", dom, "--prefix", prefix]
    ks = os.path.join(a.work, "keystore")
    subprocess.run(["rm", "-rf", ks], check=True)
    r = subprocess.run([os.path.join(a.repo, "scripts", "make_keystore.sh"), "--out", ks,
                        "--days", "2", "--prefix", prefix], capture_output=True, text=True,
                       timeout=120)
    check(r.returncode == 0, f"keystore made ({r.stderr.strip()[-200:]})")
    sec = lambda identity: ["--keystore", ks, "--identity", identity]  # noqa: E731
    cfg = os.path.join(a.work, "planner_secure.yaml")
    open(cfg, "w").write(f"dds: {{security: {{keystore: '{ks}', identity: planner}}}}\n")
    plog = os.path.join(a.work, "planner_secure.log")
    planner = procs.start([os.path.join(a.dds_bin, "ffrs_planner"), "--config", cfg] + common,
                          "planner_secure.log")
    procs.start([os.path.join(a.dds_bin, "ffrs_map_pub"), mapfile] + common + sec("hq"),
                "map_pub_secure.log")
    check(tf.wait_log(plog, "map accepted", 40), "the secured planner has hq's map")
    zones = os.path.join(a.dds_bin, "ffrs_zones")
    r = subprocess.run([zones] + common + sec("shooter") + ["--circle", "c:60,30,8", "--for", "1"],
                       capture_output=True, text=True, timeout=60)
    check(r.returncode == 1 and "Not Allowed By Security" in r.stderr,
          f"a robot may not publish hazard zones ({r.stderr.strip()[-160:]})")
    r = subprocess.run([zones] + common + ["--circle", "open:60,30,8", "--wait", "2", "--for", "2"],
                       capture_output=True, text=True, timeout=60)
    check(r.returncode == 0 and "no reader matched" in r.stdout,
          f"an unsecured ffrs_zones matches no secured planner ({r.stdout.strip()})")
    zp = procs.start([zones] + common + sec("hq") + ["--circle", "hq-gas:60,30,8", "--wait", "20"],
                     "zones_secure.log")
    check(tf.wait_log(plog, "zones accepted: 1 zones, ", 40), "the secured planner took hq's zones")
    log = open(plog).read()
    check("[zones]" in log and log.count("zones accepted") == 1,
          "only hq's set reached the secured planner")
    check(planner.poll() is None and zp.poll() is None, "secured planner and publisher running")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--dds-bin", required=True)
    ap.add_argument("--probe", required=True)
    ap.add_argument("--repo", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--domain", type=int, required=True)
    a = ap.parse_args()
    os.makedirs(a.work, exist_ok=True)
    for var in ("CYCLONEDDS_URI", "FASTRTPS_DEFAULT_PROFILES_FILE"):
        check(var in os.environ, f"{var} is set (loopback only)")
    dom, prefix = str(a.domain), f"zones{os.getpid()}/"
    procs = tf.Procs(a.work)
    bin_ = lambda name: os.path.join(a.dds_bin, name)  # noqa: E731
    T = ffrs_topic_table.load(a.dds_bin)
    log = lambda name: os.path.join(a.work, name)  # noqa: E731
    mapfile = log("yard.yaml")
    m = yard(mapfile)
    common = ["--domain", dom, "--prefix", prefix]

    def goal(name, extra=()):
        csv = log(f"path_{name}.csv")
        if os.path.exists(csv):
            os.remove(csv)
        r = subprocess.run(tf.goal_cmd(a, dom, prefix, START, GOAL,
                                       ["--id", name, "--timeout", "40", "--path-out", csv] +
                                       list(extra)), capture_output=True, text=True, timeout=60)
        print(f"--- goal {name} (rc {r.returncode})\n{r.stdout}{r.stderr}", flush=True)
        pts = tf.load_path_csv(csv) if r.returncode == 0 and os.path.exists(csv) else None
        return r, pts

    def zones(args, name, hold=True):
        """Starts ffrs_zones; returns the process once it printed its line."""
        p = procs.start([bin_("ffrs_zones")] + common + args, f"zones_{name}.log")
        end = time.monotonic() + 20
        while time.monotonic() < end and "published" not in open(log(f"zones_{name}.log")).read():
            if p.poll() is not None:
                break
            time.sleep(0.05)
        out = open(log(f"zones_{name}.log")).read()
        check("published" in out, f"ffrs_zones {name}: {out.strip()}")
        return p

    def statuses(planner_log, text, count, timeout=20):
        """Waits until the planner logged `text` `count` times."""
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            if open(planner_log).read().count(text) >= count:
                return True
            time.sleep(0.05)
        return False

    def keeps_out(name, pts, r, hits, what):
        if pts is not None:
            err = tf.path_problem(m, pts, START, GOAL)
            check(err is None, f"{name}: a valid path ({err})")
            err = zone_problem(pts, hits)
            check(err is None, f"{name}: every footprint keeps out of {what} ({err})")
        else:
            check(r.returncode == 1 and "reason:" in r.stdout,
                  f"{name}: or the request is rejected with a reason (rc {r.returncode})")

    cx, cy, cr = CIRCLE[1:]
    in_circle = lambda x, y, t: footprint_hits_circle(x, y, t, cx, cy, cr)  # noqa: E731
    in_wall = lambda x, y, t: footprint_hits_polygon(x, y, t, WALL[1])  # noqa: E731
    circle_arg = ["--circle", "%s:%g,%g,%g" % CIRCLE]
    try:
        # Bad zones are refused by the tool itself: exit 2, a reason, nothing published.
        for args, why in ((["--polygon", "wall:0,0;5,0"], "3 to 1024 vertices (got 2)"),
                          (["--circle", "gas:1,2,nan"], "radius"),
                          (["--circle", "gas:1,2"], "expected ID:X,Y,R"),
                          (["--circle", "g:1,1,1", "--clear"], "--clear"),
                          (["--polygon", "bow:0,0;4,4;4,0;0,4"], "not simple"),
                          ([], "nothing to publish")):
            r = subprocess.run([bin_("ffrs_zones")] + common + ["--wait", "0"] + args,
                               capture_output=True, text=True, timeout=20)
            check(r.returncode == 2 and why in r.stderr and "published" not in r.stdout,
                  f"ffrs_zones {' '.join(args)}: exit 2 with '{why}' ({r.stderr.strip()})")
        bad_file = log("bad_zones.yaml")
        open(bad_file, "w").write("zones:\n  - id: a\n    circle: {x: 1, y: 2, radius: 3, z: 4}\n")
        r = subprocess.run([bin_("ffrs_zones")] + common + ["--wait", "0", "--file", bad_file],
                           capture_output=True, text=True, timeout=20)
        check(r.returncode == 2 and "zones[0].circle: unknown key 'z'" in r.stderr,
              f"a bad zones file: exit 2 naming the key ({r.stderr.strip()})")

        pub = procs.start([bin_("ffrs_map_pub"), mapfile] + common, "map_pub.log")
        planner = procs.start([bin_("ffrs_planner")] + common, "planner.log")
        plog = log("planner.log")
        check(tf.wait_log(plog, "map accepted", 30), "planner has the map")

        r, original = goal("original")
        check(original is not None, "the goal is planned on the open yard")
        if original is None:
            return
        check(tf.path_problem(m, original, START, GOAL) is None, "the original path is valid")
        check(zone_problem(original, in_circle) is not None,
              "the original path runs through the circle to be published")
        check(zone_problem(original, in_wall) is not None,
              "the original path runs through the wall to be published")

        # circle
        zp = zones(circle_arg, "circle")
        check(statuses(plog, "zones accepted: 1 zones, ", 1),
              "the planner accepted the circle (status and log)")
        blocked = re.search(r"zones accepted: 1 zones, (\d+) cells blocked", open(plog).read())
        # Cells of 1 m overlapping a circle of radius 8: at least its area, at most the area of
        # the circle grown by a cell's diagonal.
        n = int(blocked.group(1)) if blocked else 0
        check(math.pi * 8 ** 2 <= n <= math.pi * (8 + math.sqrt(2)) ** 2,
              f"the circle blocks {n} cells")
        r, pts = goal("circle")
        keeps_out("circle", pts, r, in_circle, "the circle")
        zp.send_signal(signal.SIGTERM)
        zp.wait(10)

        # polygon: replaces the circle
        zp = zones(["--polygon", WALL[0] + ":" + ";".join("%g,%g" % v for v in WALL[1])],
                   "polygon")
        check(statuses(plog, "zones accepted: 1 zones, ", 2), "the planner accepted the polygon")
        r, pts = goal("polygon")
        keeps_out("polygon", pts, r, in_wall, "the polygon")
        zp.send_signal(signal.SIGTERM)
        zp.wait(10)

        # clear
        zp = zones(["--clear"], "clear")
        check(statuses(plog, "zones accepted: 0 zones, 0 cells blocked", 1),
              "the planner accepted the empty set")
        r, pts = goal("cleared")
        check(pts is not None and len(pts) == len(original) and
              max(math.dist(p[:2], q[:2]) for p, q in zip(pts, original)) < 1e-3,
              "after --clear the original route again")
        zp.send_signal(signal.SIGTERM)
        zp.wait(10)

        # malformed sets: refused, the circle published before them stays in use. A watcher
        # of the plan-status topic sees the statuses as they are published.
        echo = procs.start([bin_("ffrs_echo")] + common, "echo.log")
        time.sleep(1.0)  # discovery (it would otherwise get only the last status: history 1)
        zp = zones(circle_arg + ["--wait", "10"], "circle2")
        check(statuses(plog, "zones accepted: 1 zones, ", 3), "the circle again")
        for kind, why in (("zones_2vertex",
                           "zone 'probe-2-vertices': a polygon needs 3 to 1024 vertices (got 2)"),
                          ("zones_nan", "zone 'probe-nan-radius': the radius must be finite")):
            r = subprocess.run([a.probe, "--forge", T.hazard_zones, "--forge-type", kind] +
                               common, capture_output=True, text=True, timeout=30)
            check(r.returncode == 0 and "written" in r.stdout, f"{kind} written ({r.stdout})")
            check(statuses(plog, why, 1), f"{kind}: refused with the reason '{why}'")
        check("the previous 1 zones stay in use" in open(plog).read(),
              "the refusal says that the previous set stays in use")
        check(planner.poll() is None, "the planner still runs")
        r, pts = goal("after-malformed")
        check(pts is not None or r.returncode == 1, "the planner still plans")
        keeps_out("after-malformed", pts, r, in_circle, "the circle kept in use")
        # The statuses are on the plan-status topic.
        echo.send_signal(signal.SIGTERM)
        echo.wait(10)
        seen = open(log("echo.log")).read()
        for pattern in (r"accepted \(12\) zones accepted: 1 zones, \d+ cells blocked",
                        r"invalid_input \(1\) hazard zones refused: zone 'probe-2-vertices'",
                        r"invalid_input \(1\) hazard zones refused: zone 'probe-nan-radius'"):
            check(re.search(r"status \[zones\] robot=\S+ " + pattern, seen) is not None,
                  f"on the plan-status topic: {pattern}")

        # late: a planner started while only the zone publisher (the circle) runs.
        for p in (planner, pub):
            p.send_signal(signal.SIGTERM)
            p.wait(10)
        planner = procs.start([bin_("ffrs_planner")] + common, "planner2.log")
        plog = log("planner2.log")
        check(statuses(plog, "zones accepted: 1 zones, applied when a map arrives", 1),
              "the late planner got the zones before any map (transient local)")
        r = subprocess.run(tf.goal_cmd(a, dom, prefix, START, GOAL,
                                       ["--id", "before-map", "--map-wait", "0", "--timeout", "20"]),
                           capture_output=True, text=True, timeout=40)
        check(r.returncode == 1 and "status: no_map" in r.stdout,
              f"a request before the map is answered no_map ({r.stdout.strip()})")
        pub = procs.start([bin_("ffrs_map_pub"), mapfile] + common, "map_pub2.log")
        check(statuses(plog, "map accepted", 1), "the late planner has the map")
        check(re.search(r"map accepted: 120 x 60 cells at 1.000 m; 1 hazard zones applied, \d+ "
                        r"cells blocked", open(plog).read()) is not None,
              "the map arrived with the zones applied")
        r, pts = goal("late")
        keeps_out("late", pts, r, in_circle, "the circle")
        check(planner.poll() is None and zp.poll() is None, "planner and zone publisher running")
        procs.stop_all()
        part_secure(a, procs, mapfile)
    finally:
        procs.stop_all()
    if tf.FAILURES:
        print(f"{len(tf.FAILURES)} failures")
        return 1
    print("all hazard zone tests passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
