#!/usr/bin/env python3
"""System test of the fleet coordinator over DDS (loopback, own domain and prefix): the
coordinator and the map publisher as processes, missions injected by ffrs_mission, the routes
received and checked (curvature by the bench README formula, spacing, no reverse, ends), a
too-short hose rejected with the shortfall, an unreachable target rejected, and a new mission
superseding the old one."""
import argparse
import csv
import math
import os
import signal
import subprocess
import sys
import time

FAILURES = []


def check(cond, msg):
    print(("ok: " if cond else "FAIL: ") + msg, flush=True)
    if not cond:
        FAILURES.append(msg)


def load(path):
    with open(path) as f:
        return [(float(r["x"]), float(r["y"]), float(r["yaw"])) for r in csv.DictReader(f)]


def polyline_problems(pts, is_robot_path=True):
    if len(pts) < 2:
        return "fewer than 2 points"
    for i in range(len(pts) - 2):
        ax, ay = pts[i + 1][0] - pts[i][0], pts[i + 1][1] - pts[i][1]
        bx, by = pts[i + 2][0] - pts[i + 1][0], pts[i + 2][1] - pts[i + 1][1]
        la = math.hypot(ax, ay)
        if la <= 0 or (is_robot_path and la > 1.0):
            return f"segment {i} has length {la}"
        if is_robot_path and ax * math.cos(pts[i][2]) + ay * math.sin(pts[i][2]) <= 0:
            return f"segment {i} is reverse"
        k = math.atan2(abs(ax * by - ay * bx), ax * bx + ay * by) / la
        if k > 0.2:
            return f"curvature {k:.4f} at point {i + 1}"
    return None


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", required=True, help="folder with ffrs_coordinator, ffrs_mission")
    ap.add_argument("--dds-bin", required=True, help="folder with ffrs_map_pub")
    ap.add_argument("--repo", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--domain", type=int, default=43)
    a = ap.parse_args()
    os.makedirs(a.work, exist_ok=True)
    dom, prefix = str(a.domain), f"mission{os.getpid()}/"
    mapfile = os.path.join(a.repo, "config", "maps", "petrochem.yaml")
    check("CYCLONEDDS_URI" in os.environ, "CYCLONEDDS_URI is set (loopback only)")
    procs = []
    try:
        procs.append(subprocess.Popen([os.path.join(a.dds_bin, "ffrs_map_pub"), mapfile, "--domain",
                                       dom, "--prefix", prefix],
                                      stdout=open(os.path.join(a.work, "map_pub.log"), "w"),
                                      stderr=subprocess.STDOUT))
        coord = subprocess.Popen([os.path.join(a.bin, "ffrs_coordinator"), "--config",
                                  os.path.join(a.repo, "config", "coordinator.yaml"), "--domain",
                                  dom, "--prefix", prefix],
                                 stdout=open(os.path.join(a.work, "coordinator.log"), "w"),
                                 stderr=subprocess.STDOUT)
        procs.append(coord)
        time.sleep(1.0)
        mission = [os.path.join(a.bin, "ffrs_mission"), "--domain", dom, "--prefix", prefix,
                   "--shooter-pose", "12,14,0", "--hose-pose", "4,14,0", "--timeout", "60"]
        out = os.path.join(a.work, "routes")
        os.makedirs(out, exist_ok=True)
        picture = os.path.join(a.work, "mission_m1.svg")
        r = subprocess.run(mission + ["--id", "m1", "--target", "120,15,0", "--source", "10,5",
                                      "--out", out, "--picture", picture],
                           capture_output=True, text=True)
        print(r.stdout, r.stderr)
        check(r.returncode == 0 and "state: planned" in r.stdout, "mission m1 planned")
        check("checks: passed" in r.stdout and "collisions" in r.stdout,
              "ffrs_mission checked the routes on the received map")
        svg = open(picture).read() if os.path.exists(picture) else ""
        check(all(s in svg for s in ("shooter route", "hose robot route", "rollback", "laid hose",
                                     "0.2 limit")), "mission picture shows routes and the limit")
        if r.returncode == 0:
            for name in ("shooter", "hose", "rollback"):
                pts = load(os.path.join(out, name + ".csv"))
                err = polyline_problems(pts)
                check(err is None, f"{name} route satisfies the constraints ({err})")
            shooter = load(os.path.join(out, "shooter.csv"))
            check(math.dist(shooter[-1][:2], (120, 15)) < 1e-3 and
                  abs(math.atan2(shooter[-1][1] - shooter[-2][1], shooter[-1][0] - shooter[-2][0]))
                  < math.radians(1), "shooter reaches the target with its heading")
            hose = load(os.path.join(out, "hose.csv"))
            gap = math.dist(hose[-1][:2], shooter[-1][:2])
            check(3.5 < gap < 30, f"hose robot stops behind the shooter ({gap:.1f} m)")
            laid = load(os.path.join(out, "laid_hose.csv"))
            err = polyline_problems(laid, is_robot_path=False)
            check(err is None, f"laid hose bends no tighter than 5 m ({err})")
            length = sum(math.dist(laid[i][:2], laid[i + 1][:2]) for i in range(len(laid) - 1))
            check(length <= 300, f"laid hose {length:.1f} m fits the 300 m hose")
            check(math.dist(laid[-1][:2], (10, 5)) <= 2.0 + 1e-6, "hose ends at the water source")
        r = subprocess.run(mission + ["--id", "m2", "--target", "120,15,0", "--source", "10,5",
                                      "--hose-length", "50"], capture_output=True, text=True)
        print(r.stdout)
        check(r.returncode == 1 and "rejected" in r.stdout and "short by" in r.stdout,
              "a 50 m hose is rejected with the shortfall")
        r = subprocess.run(mission + ["--id", "m3", "--target", "40,30,0", "--source", "10,5"],
                           capture_output=True, text=True)
        print(r.stdout)
        check(r.returncode == 1 and "rejected" in r.stdout, "an unreachable target (dead-end corridor between buildings) is rejected")
        # A new mission supersedes the planned one (m1 was the last planned).
        r = subprocess.run(mission + ["--id", "m4", "--target", "100,15,0", "--source", "10,5"],
                           capture_output=True, text=True)
        check(r.returncode == 0, "mission m4 planned")
        log = open(os.path.join(a.work, "coordinator.log")).read()
        check("[m1] superseded" in log, "m1 superseded by m4")
        coord.send_signal(signal.SIGTERM)
        check(coord.wait(10) == 0, "coordinator exits cleanly")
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
    print("all mission tests passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
