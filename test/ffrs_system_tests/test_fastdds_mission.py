#!/usr/bin/env python3
"""System test of the mission mode of ffrs_fastdds_client (Fast DDS) against the real fleet
coordinator (Cyclone DDS) on loopback, own domain and topic prefixes.

Part 1, coordinator + ffrs_map_pub: a mission before any pose rejected with the reason; a
planned mission whose four routes are received and checked from the client's CSVs (curvature by
the bench README's discrete formula <= 0.2 1/m, spacing <= 1 m, no reverse, the shooter ends at
the target pose, the printed lengths are those of the CSVs, the laid hose ends at the water
source); a 50 m hose rejected with the shortfall; a further planned mission to another target
whose routes (not the earlier mission's, which the client receives first) are written.
Part 2, a coordinator without a map publisher: a mission before any map is rejected with the
reason, then the client publishes the map itself (--map) and the mission plans.
"""
import argparse
import csv
import math
import os
import re
import signal
import subprocess
import sys
import time

FAILURES = []
KAPPA_MAX = 0.2  # [1/m]


def check(cond, msg):
    print(("ok: " if cond else "FAIL: ") + msg, flush=True)
    if not cond:
        FAILURES.append(msg)


def load(path):
    with open(path) as f:
        return [(float(r["x"]), float(r["y"]), float(r["yaw"])) for r in csv.DictReader(f)]


def length(pts):
    return sum(math.dist(pts[i][:2], pts[i + 1][:2]) for i in range(len(pts) - 1))


def polyline_problems(pts, is_robot_path=True):
    """None or the first violated constraint. Curvature by the bench README's discrete formula:
    the turning angle between consecutive segments over the first segment's length."""
    if len(pts) < 2:
        return "fewer than 2 points"
    for i in range(len(pts) - 1):
        ax, ay = pts[i + 1][0] - pts[i][0], pts[i + 1][1] - pts[i][1]
        la = math.hypot(ax, ay)
        if la <= 0 or (is_robot_path and la > 1.0 + 1e-9):
            return f"segment {i} has length {la}"
        if is_robot_path and ax * math.cos(pts[i][2]) + ay * math.sin(pts[i][2]) <= 0:
            return f"segment {i} is reverse"
        if i + 2 < len(pts):
            bx, by = pts[i + 2][0] - pts[i + 1][0], pts[i + 2][1] - pts[i + 1][1]
            k = math.atan2(abs(ax * by - ay * bx), ax * bx + ay * by) / la
            if k > KAPPA_MAX + 1e-9:
                return f"curvature {k:.4f} 1/m at point {i + 1}"
    return None


def field(stdout, name):
    m = re.search(r"^" + re.escape(name) + r": ([-0-9.]+)", stdout, re.M)
    return float(m.group(1)) if m else None


def angle_diff(a, b):
    return abs(math.atan2(math.sin(a - b), math.cos(a - b)))


def run(cmd, timeout=90):
    t0 = time.monotonic()
    try:
        r = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        check(False, f"{' '.join(cmd)} finished within {timeout} s")
        return None, timeout
    dt = time.monotonic() - t0
    print("$", " ".join(cmd), f"(exit {r.returncode}, {dt:.2f} s)")
    print(r.stdout, r.stderr, flush=True)
    return r, dt


def check_planned(r, out, target, source, what):
    check(r is not None and r.returncode == 0 and "state: planned" in r.stdout,
          f"{what}: planned, exit 0")
    if r is None or r.returncode != 0:
        return
    check("shooter ends at target: yes" in r.stdout, f"{what}: client reports shooter at target")
    routes = {}
    for name in ("shooter", "hose", "rollback", "laid_hose"):
        f = os.path.join(out, name + ".csv")
        check(os.path.exists(f), f"{what}: {name}.csv written")
        if not os.path.exists(f):
            return
        routes[name] = load(f)
    for name in ("shooter", "hose", "rollback"):
        err = polyline_problems(routes[name])
        check(err is None, f"{what}: {name} route: kappa <= 0.2, spacing <= 1 m, "
              f"no reverse ({err}; {len(routes[name])} points)")
    err = polyline_problems(routes["laid_hose"], is_robot_path=False)
    check(err is None, f"{what}: laid hose bends no tighter than 5 m ({err})")
    sh = routes["shooter"]
    tx, ty, tyaw = target
    check(math.dist(sh[-1][:2], (tx, ty)) < 1e-3, f"{what}: shooter ends at the target position")
    end_heading = math.atan2(sh[-1][1] - sh[-2][1], sh[-1][0] - sh[-2][0])
    check(angle_diff(end_heading, math.radians(tyaw)) < math.radians(1) and
          angle_diff(sh[-1][2], math.radians(tyaw)) < math.radians(1),
          f"{what}: shooter arrives with the target heading ({math.degrees(end_heading):.2f} deg)")
    # The lengths the coordinator announced are those of the routes the client received.
    for key, name in (("shooter route", "shooter"), ("hose robot route", "hose"),
                      ("rollback", "rollback")):
        announced = field(r.stdout, key)
        check(announced is not None and abs(announced - length(routes[name])) < 0.06,
              f"{what}: {key} {announced} m = CSV length {length(routes[name]):.2f} m")
    hose = routes["hose"]
    gap = math.dist(hose[-1][:2], sh[-1][:2])
    check(3.5 < gap < 30, f"{what}: hose robot stops behind the shooter ({gap:.1f} m)")
    laid = routes["laid_hose"]
    check(math.dist(laid[-1][:2], source) <= 2.0 + 1e-6, f"{what}: laid hose ends at the source")
    used = field(r.stdout, "hose used")
    check(used is not None and length(laid) <= used <= 300 + 1e-6,
          f"{what}: hose used {used} m covers the laid {length(laid):.1f} m and fits 300 m")


def start(cmd, log):
    return subprocess.Popen(cmd, stdout=open(log, "w"), stderr=subprocess.STDOUT)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--client", required=True, help="ffrs_fastdds_client")
    ap.add_argument("--fleet-bin", required=True, help="folder with ffrs_coordinator")
    ap.add_argument("--dds-bin", required=True, help="folder with ffrs_map_pub")
    ap.add_argument("--repo", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--domain", type=int, default=44)
    a = ap.parse_args()
    os.makedirs(a.work, exist_ok=True)
    check("CYCLONEDDS_URI" in os.environ and "FASTRTPS_DEFAULT_PROFILES_FILE" in os.environ,
          "loopback configurations set for Cyclone DDS and Fast DDS")
    check(bool(a.client) and os.access(a.client, os.X_OK), f"ffrs_fastdds_client built ({a.client})")
    if FAILURES:
        return 1
    dom = str(a.domain)
    pre_a, pre_b = f"fdm{os.getpid()}a/", f"fdm{os.getpid()}b/"
    mapfile = os.path.join(a.repo, "config", "maps", "petrochem.yaml")
    coord_cfg = os.path.join(a.repo, "config", "coordinator.yaml")
    coordinator = os.path.join(a.fleet_bin, "ffrs_coordinator")
    procs = []
    try:
        # ---- part 1: coordinator and map publisher (Cyclone), missions from Fast DDS
        procs.append(start([os.path.join(a.dds_bin, "ffrs_map_pub"), mapfile, "--domain", dom,
                            "--prefix", pre_a], os.path.join(a.work, "map_pub.log")))
        coord_a = start([coordinator, "--config", coord_cfg, "--domain", dom, "--prefix", pre_a],
                        os.path.join(a.work, "coordinator_a.log"))
        procs.append(coord_a)
        base = [a.client, "--mission", "--domain", dom, "--timeout", "60"]
        # Ready when the coordinator has the map: before it a mission is rejected for the map,
        # after it (no robot pose sent yet) for the missing poses.
        ready, probe_deadline, n = None, time.monotonic() + 30, 0
        while ready is None and time.monotonic() < probe_deadline:
            n += 1
            r, _ = run(base + ["--prefix", pre_a, "--target", "170,70,45", "--source", "35,10",
                               "--mission-id", f"probe{n}"])
            if r is not None and "reason: no pose received yet" in r.stdout:
                ready = r
            elif r is None or "reason: no map received yet" not in r.stdout:
                break
            else:
                time.sleep(0.2)
        check(ready is not None and ready.returncode == 1 and "state: rejected" in ready.stdout,
              f"a mission before any robot pose is rejected with the reason ({n} probes until "
              "the coordinator had the map)")
        poses = ["--shooter-pose", "20,10,90", "--hose-pose", "20,4,90"]
        target, source = (170.0, 70.0, 45.0), (35.0, 10.0)
        mission = ["--target", "170,70,45", "--source", "35,10"]
        out = os.path.join(a.work, "routes_f1")
        r, dt = run(base + ["--prefix", pre_a] + poses + mission + ["--mission-id", "f1",
                                                                    "--out", out])
        check_planned(r, out, target, source, "mission f1 (map from ffrs_map_pub)")
        if r is not None:
            check("mission: f1" in r.stdout, "f1: the client prints the mission id")
            for key in ("plan time", "status_ms", "routes_ms", "discovery_ms"):
                check(field(r.stdout, key) is not None, f"f1: prints {key}")

        r, dt = run(base + ["--prefix", pre_a] + mission + ["--mission-id", "f2",
                                                            "--hose-length", "50"])
        check(r is not None and r.returncode == 1 and "state: rejected" in r.stdout and
              re.search(r"^reason: hose too short by [0-9.]+ m", r.stdout, re.M) is not None,
              "f2: a 50 m hose is rejected with the shortfall, exit 1")

        # A late-joining client first receives f1's routes (transient local): it must write
        # the routes of its own mission.
        out = os.path.join(a.work, "routes_f3")
        r, dt = run(base + ["--prefix", pre_a, "--target", "120,15,0", "--source", "35,10",
                            "--mission-id", "f3", "--out", out])
        check_planned(r, out, (120.0, 15.0, 0.0), source, "mission f3 (after f1's routes)")

        # ---- part 2: a coordinator without a map publisher
        coord_b = start([coordinator, "--config", coord_cfg, "--domain", dom, "--prefix", pre_b],
                        os.path.join(a.work, "coordinator_b.log"))
        procs.append(coord_b)
        r, dt = run(base + ["--prefix", pre_b] + mission + ["--mission-id", "g1"])
        check(r is not None and r.returncode == 1 and "state: rejected" in r.stdout and
              "reason: no map received yet" in r.stdout, "g1: rejected before any map, exit 1")
        out = os.path.join(a.work, "routes_g2")
        r, dt = run(base + ["--prefix", pre_b, "--map", mapfile] + poses + mission +
                    ["--mission-id", "g2", "--out", out])
        check_planned(r, out, target, source, "mission g2 (map published by the client)")
        for p, name in ((coord_a, "coordinator a"), (coord_b, "coordinator b")):
            p.send_signal(signal.SIGTERM)
            try:
                check(p.wait(10) == 0, f"{name} exits cleanly")
            except subprocess.TimeoutExpired:
                check(False, f"{name} exits within 10 s of SIGTERM")
        # The coordinator logs a status after writing it: read the log once it has stopped.
        log = open(os.path.join(a.work, "coordinator_a.log")).read()
        check("[f1] planned" in log and "[f2] rejected" in log,
              "coordinator log: f1 planned, f2 rejected")
    finally:
        for p in procs:
            if p.poll() is None:
                p.send_signal(signal.SIGTERM)
                try:
                    p.wait(5)
                except subprocess.TimeoutExpired:
                    p.kill()
    if FAILURES:
        print(f"{len(FAILURES)} failures")
        return 1
    print("all Fast DDS mission tests passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
