#!/usr/bin/env python3
"""System tests with real processes on loopback (CYCLONEDDS_URI / FASTRTPS_DEFAULT_PROFILES_FILE
are set by CTest): late joiner, goal injection by ffrs_goal (plan request and goal_pose), the
echo tool, Fast DDS interop, clean shutdown, and configuration errors at start-up."""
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
    if not cond:
        FAILURES.append(msg)
        print("FAIL:", msg, flush=True)
    else:
        print("ok:", msg, flush=True)


def check_path_csv(path, start, goal):
    with open(path) as f:
        pts = [(float(r["x"]), float(r["y"]), float(r["yaw"])) for r in csv.DictReader(f)]
    if len(pts) < 2:
        return "fewer than 2 points"
    if math.dist(pts[0][:2], start[:2]) > 1e-3 or math.dist(pts[-1][:2], goal[:2]) > 1e-3:
        return "does not run from the start to the goal"
    for i in range(len(pts) - 2):
        ax, ay = pts[i + 1][0] - pts[i][0], pts[i + 1][1] - pts[i][1]
        bx, by = pts[i + 2][0] - pts[i + 1][0], pts[i + 2][1] - pts[i + 1][1]
        la = math.hypot(ax, ay)
        if la > 1.0 or la <= 0:
            return f"segment {i} has length {la}"
        if ax * math.cos(pts[i][2]) + ay * math.sin(pts[i][2]) <= 0:
            return f"segment {i} is reverse"
        k = math.atan2(abs(ax * by - ay * bx), ax * bx + ay * by) / la
        if k > 0.2:
            return f"curvature {k} at point {i + 1}"
    return None


class Procs:
    def __init__(self):
        self.procs = []

    def start(self, args, log):
        p = subprocess.Popen(args, stdout=open(log, "w"), stderr=subprocess.STDOUT)
        self.procs.append(p)
        return p

    def stop_all(self):
        for p in self.procs:
            if p.poll() is None:
                p.send_signal(signal.SIGTERM)
        for p in self.procs:
            try:
                p.wait(5)
            except subprocess.TimeoutExpired:
                p.kill()


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", required=True)
    ap.add_argument("--repo", required=True)
    ap.add_argument("--fastdds-client", default="")
    ap.add_argument("--work", required=True)
    ap.add_argument("--domain", type=int, default=42)
    a = ap.parse_args()
    os.makedirs(a.work, exist_ok=True)
    exe = lambda name: os.path.join(a.bin, name)
    mapfile = os.path.join(a.repo, "config", "maps", "petrochem.yaml")
    config = os.path.join(a.repo, "config", "planner.yaml")
    dom = str(a.domain)
    prefix = f"proc{os.getpid()}/"
    for var in ("CYCLONEDDS_URI", "FASTRTPS_DEFAULT_PROFILES_FILE"):
        check(var in os.environ, f"{var} is set (loopback only)")
    procs = Procs()
    try:
        # 1. Late joiner: the map is published before the planner starts.
        mp = procs.start([exe("ffrs_map_pub"), mapfile, "--domain", dom, "--prefix", prefix],
                         os.path.join(a.work, "map_pub.log"))
        time.sleep(1.0)
        planner = procs.start([exe("ffrs_planner"), "--config", config, "--domain", dom,
                               "--prefix", prefix], os.path.join(a.work, "planner.log"))
        echo_log = os.path.join(a.work, "echo.log")
        echo = procs.start([exe("ffrs_echo"), "--domain", dom, "--prefix", prefix, "--count", "3",
                            "--timeout", "30"], echo_log)
        time.sleep(0.5)
        path_csv = os.path.join(a.work, "path.csv")
        r = subprocess.run([exe("ffrs_goal"), "--domain", dom, "--prefix", prefix, "--x", "262",
                            "--y", "118", "--yaw", "-90", "--start", "20,10,90", "--path-out",
                            path_csv, "--timeout", "30"], capture_output=True, text=True)
        print(r.stdout, r.stderr)
        check(r.returncode == 0 and "status: ok" in r.stdout, "late-joining planner plans a goal")
        if r.returncode == 0:
            err = check_path_csv(path_csv, (20, 10), (262, 118))
            check(err is None, f"received path satisfies the constraints ({err})")
        # 2. rviz2-style goal on rt/goal_pose with the start from rt/initialpose.
        r = subprocess.run([exe("ffrs_goal"), "--domain", dom, "--prefix", prefix, "--goal-pose",
                            "--robot-pose", "20,10,90", "--x", "150", "--y", "40", "--yaw", "0",
                            "--timeout", "30"], capture_output=True, text=True)
        print(r.stdout, r.stderr)
        check(r.returncode == 0 and "status: ok" in r.stdout, "goal_pose with initialpose planned")
        # 3. A failing goal: exit code 1 and the reason printed.
        r = subprocess.run([exe("ffrs_goal"), "--domain", dom, "--prefix", prefix, "--x", "0.5",
                            "--y", "75", "--yaw", "0", "--start", "20,10,90", "--timeout", "30"],
                           capture_output=True, text=True)
        check(r.returncode == 1 and "goal_in_collision" in r.stdout,
              "goal in collision reported with exit code 1")
        # 4. The echo tool printed statuses and paths.
        try:
            echo.wait(20)
        except subprocess.TimeoutExpired:
            pass
        text = open(echo_log).read()
        check("status [" in text and "path:" in text, "ffrs_echo prints statuses and paths")
        # 5. Fast DDS interop: a Fast DDS client publishes a map and a goal, receives the path.
        if a.fastdds_client and os.path.exists(a.fastdds_client):
            fprefix = f"fast{os.getpid()}/"
            fplanner = procs.start([exe("ffrs_planner"), "--config", config, "--domain", dom,
                                    "--prefix", fprefix], os.path.join(a.work, "planner_fast.log"))
            r = subprocess.run([a.fastdds_client, "--map", mapfile, "--start", "20,10,90",
                                "--goal", "262,118,-90", "--domain", dom, "--prefix", fprefix,
                                "--timeout", "30"], capture_output=True, text=True)
            print(r.stdout, r.stderr)
            check(r.returncode == 0 and "status: ok" in r.stdout,
                  "Fast DDS client and Cyclone planner exchange map, goal and path")
            fplanner.send_signal(signal.SIGTERM)
        else:
            check(False, "ffrs_fastdds_client is built (interop test)")
        # 6. Clean shutdown.
        planner.send_signal(signal.SIGINT)
        try:
            rc = planner.wait(5)
        except subprocess.TimeoutExpired:
            rc = None
        check(rc == 0, f"planner exits cleanly on SIGINT (rc={rc})")
        mp.send_signal(signal.SIGTERM)
        try:
            rc = mp.wait(5)
        except subprocess.TimeoutExpired:
            rc = None
        check(rc == 0, f"map publisher exits cleanly on SIGTERM (rc={rc})")
    finally:
        procs.stop_all()

    # 7. Configuration errors fail start-up with a message naming the key.
    for text, key in [("planner:\n  serch: {time_budget: 1}\n", "planner.serch"),
                      ("robot:\n  kappa_max: -1\n", "robot.kappa_max"),
                      ("planner:\n  search: {time_budget: abc}\n", "planner.search.time_budget")]:
        bad = os.path.join(a.work, "bad.yaml")
        with open(bad, "w") as f:
            f.write(text)
        r = subprocess.run([exe("ffrs_planner"), "--config", bad, "--domain", dom],
                           capture_output=True, text=True, timeout=20)
        check(r.returncode == 2 and f"'{key}'" in r.stderr,
              f"bad config key {key} rejected at start-up: {r.stderr.strip()}")

    if FAILURES:
        print(f"{len(FAILURES)} failures")
        return 1
    print("all process tests passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
