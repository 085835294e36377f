#!/usr/bin/env python3
"""Fault tests with real processes on loopback. CTest sets CYCLONEDDS_URI and
FASTRTPS_DEFAULT_PROFILES_FILE to the loopback configurations; each part runs on its own domain
id and topic prefix.

  planner_kill  the planner is killed (SIGKILL) while it plans a slow query: the requester
                (ffrs_goal) ends with status timeout and exit code 3 instead of waiting for
                ever; a restarted planner receives the map again (transient local) and plans
                the next goal, whose path is checked.
  coordinator   the coordinator (with a state file) is killed (SIGKILL) and later stopped
                (SIGTERM) after planning a mission and started again: robots that start late
                receive plans identical bit for bit (content hashes, time stamps included) to
                the ones published before; a reader that stays up across both restarts sees no
                other plan; the same mission sent again is answered from the published plan;
                a corrupt state file is reported and ignored.
  map_update    a map update that closes the road of a slow plan while it runs: the path that
                comes out is collision-free on the updated map (footprint checked here against
                the updated image) or the request is rejected with a reason.
"""
import argparse
import math
import os
import random
import re
import signal
import subprocess
import sys
import time

import ffrs_topic_table

FAILURES = []

# Footprint of the default robot (config/planner.yaml): rear-axle poses.
LENGTH, WIDTH, REAR = 3.0, 2.0, 0.5
# A long query on config/maps/petrochem.yaml: from the staging yard to the far side of the
# plant, arriving southwards (296 m).
SLOW_START, SLOW_GOAL = (20.0, 10.0, 90.0), (262.0, 118.0, -90.0)
# Search settings that make the planner slow (plain A*: weight 1, no escalation, no early Dubins
# shots, fine bins). HOPELESS: 0.5 m primitives and steep steering penalties, about 10 s (10.1 s,
# 1.7 M expansions, measured on 2026-12-17; without the penalties 4.1 s), far beyond the 1 s of CPU
# after which the test kills the planner. SLOW: solvable, about 1 s:
# steep steering penalties that the heuristic does not see make plain A* expand about 86,000
# states (0.75-0.98 s measured on the idle 2-core machine on 2026-12-17; without the penalties the
# faster search of 2026-12-17 needed only 0.26-0.29 s, too short for the map update to land).
HOPELESS_SEARCH = """robot: {id: shooter}
planner:
  search: {heuristic_weight: 1.0, max_heuristic_weight: 1.0, escalate_every: 100000000,
           xy_resolution: 0.5, heading_bins: 72, step: 0.5, analytic_every: 100000,
           switch_penalty: 6.0, curve_penalty: 0.3,
           max_expansions: 100000000, time_budget: 60}
"""
SLOW_SEARCH = """robot: {id: shooter}
planner:
  search: {heuristic_weight: 1.0, max_heuristic_weight: 1.0, escalate_every: 100000000,
           xy_resolution: 0.25, heading_bins: 144, step: 1.0, curvature_steps: 6,
           switch_penalty: 6.0, curve_penalty: 0.3,
           analytic_every: 100000, max_expansions: 100000000, time_budget: 60}
"""
# The map update: a 15 m x 40 m block across the slow query's diagonal through the open plant
# (x 145..160 m, y 35..75 m); the road around it stays open.
WALL = (145.0, 35.0, 160.0, 75.0)


def cpu_seconds(pid):
    """CPU time (user + system) of a process [s], from /proc/<pid>/stat."""
    with open(f"/proc/{pid}/stat") as f:
        rest = f.read().rsplit(")", 1)[1].split()
    return (int(rest[11]) + int(rest[12])) / os.sysconf("SC_CLK_TCK")


def wait_log(path, text, timeout=30):
    """Waits until `text` appears in the log file."""
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if text in open(path).read():
            return True
        time.sleep(0.05)
    return False


def wait_busy(pid, seconds, timeout=60):
    """Waits until the process has used `seconds` of CPU from now: it is planning (an idle
    planner blocks in its waitset and uses none)."""
    base, end = cpu_seconds(pid), time.monotonic() + timeout
    while time.monotonic() < end:
        if cpu_seconds(pid) - base >= seconds:
            return True
        time.sleep(0.02)
    return False


def check(cond, msg):
    print(("ok: " if cond else "FAIL: ") + msg, flush=True)
    if not cond:
        FAILURES.append(msg)
    return cond


class Procs:
    def __init__(self, work):
        self.work, self.procs = work, []

    def start(self, args, log, mode="w"):
        p = subprocess.Popen(args, stdout=open(os.path.join(self.work, log), mode),
                             stderr=subprocess.STDOUT, text=True)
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
                p.wait()


# ---------------------------------------------------------------------------------------------
# Maps: PGM (P5) read and written here, occupancy as the map loader decides it (trinary).


def read_map(yaml_path):
    meta = {}
    for line in open(yaml_path):
        if ":" in line:
            k, v = line.split(":", 1)
            meta[k.strip()] = v.strip()
    img = os.path.join(os.path.dirname(yaml_path), meta["image"])
    data = open(img, "rb").read()
    tokens, i = [], 0
    while len(tokens) < 4:
        while data[i:i + 1].isspace():
            i += 1
        if data[i:i + 1] == b"#":
            while data[i:i + 1] != b"\n":
                i += 1
            continue
        j = i
        while not data[j:j + 1].isspace():
            j += 1
        tokens.append(data[i:j])
        i = j
    w, h = int(tokens[1]), int(tokens[2])
    pixels = bytearray(data[i + 1:i + 1 + w * h])
    origin = [float(v) for v in meta["origin"].strip("[]").split(",")]
    return {"w": w, "h": h, "px": pixels, "res": float(meta["resolution"]),
            "origin": origin[:2], "occ": float(meta["occupied_thresh"]),
            "free": float(meta["free_thresh"]), "negate": int(meta.get("negate", "0"))}


def write_map(m, yaml_path):
    base = os.path.splitext(yaml_path)[0]
    with open(base + ".pgm", "wb") as f:
        f.write(b"P5\n%d %d\n255\n" % (m["w"], m["h"]) + bytes(m["px"]))
    with open(yaml_path, "w") as f:
        f.write(f"image: {os.path.basename(base)}.pgm\nresolution: {m['res']}\n"
                f"origin: [{m['origin'][0]}, {m['origin'][1]}, 0.0]\nnegate: {m['negate']}\n"
                f"occupied_thresh: {m['occ']}\nfree_thresh: {m['free']}\nmode: trinary\n")


def blocked(m, x, y):
    c = math.floor((x - m["origin"][0]) / m["res"])
    r = math.floor((y - m["origin"][1]) / m["res"])
    if c < 0 or r < 0 or c >= m["w"] or r >= m["h"]:
        return True
    v = m["px"][(m["h"] - 1 - r) * m["w"] + c]
    p = v / 255.0 if m["negate"] else (255 - v) / 255.0
    return not p < m["free"]  # occupied or unknown


def block_rect(m, x0, y0, x1, y1):
    """Marks the cells of the rectangle [x0, x1] x [y0, y1] (metres) occupied."""
    for r in range(m["h"]):
        y = m["origin"][1] + (r + 0.5) * m["res"]
        if not y0 <= y <= y1:
            continue
        for c in range(m["w"]):
            x = m["origin"][0] + (c + 0.5) * m["res"]
            if x0 <= x <= x1:
                m["px"][(m["h"] - 1 - r) * m["w"] + c] = 0


def footprint_collision(m, x, y, yaw, step=0.1):
    cy, sy = math.cos(yaw), math.sin(yaw)
    n_l, n_w = int((LENGTH) / step) + 1, int(WIDTH / step) + 1
    for i in range(n_l):
        a = -REAR + min(i * step, LENGTH)
        for j in range(n_w):
            b = -WIDTH / 2 + min(j * step, WIDTH)
            if blocked(m, x + a * cy - b * sy, y + a * sy + b * cy):
                return (x + a * cy - b * sy, y + a * sy + b * cy)
    return None


def load_path_csv(path):
    rows = []
    for line in open(path).read().splitlines()[1:]:
        _, x, y, yaw = line.split(",")
        rows.append((float(x), float(y), float(yaw)))
    return rows


def path_problem(m, pts, start, goal):
    """None when the path runs from start to goal, forward, curvature <= 0.2 1/m, and the
    footprint is clear of the map `m` at every point and every 0.1 m between."""
    if len(pts) < 2:
        return "fewer than 2 points"
    if math.dist(pts[0][:2], start[:2]) > 1e-3 or math.dist(pts[-1][:2], goal[:2]) > 1e-3:
        return "does not run from the start to the goal"
    for i in range(len(pts) - 1):
        (x0, y0, t0), (x1, y1, t1) = pts[i], pts[i + 1]
        seg = math.hypot(x1 - x0, y1 - y0)
        if seg <= 0 or seg > 1.0:
            return f"segment {i} has length {seg}"
        if (x1 - x0) * math.cos(t0) + (y1 - y0) * math.sin(t0) <= 0:
            return f"segment {i} is reverse"
        n = max(1, math.ceil(seg / 0.1))
        dt = math.atan2(math.sin(t1 - t0), math.cos(t1 - t0))
        for k in range(n + 1):
            f = k / n
            hit = footprint_collision(m, x0 + f * (x1 - x0), y0 + f * (y1 - y0), t0 + f * dt)
            if hit:
                return f"footprint at segment {i} hits a blocked cell at ({hit[0]:.1f}, {hit[1]:.1f})"
        if i + 2 < len(pts):
            x2, y2 = pts[i + 2][:2]
            ax, ay, bx, by = x1 - x0, y1 - y0, x2 - x1, y2 - y1
            k = math.atan2(abs(ax * by - ay * bx), ax * bx + ay * by) / seg
            if k > 0.2:
                return f"curvature {k:.4f} at point {i + 1}"
    return None


def goal_cmd(a, dom, prefix, start, goal, extra=()):
    return [os.path.join(a.dds_bin, "ffrs_goal"), "--domain", dom, "--prefix", prefix,
            "--start", "%g,%g,%g" % start, "--x", str(goal[0]), "--y", str(goal[1]),
            "--yaw", str(goal[2])] + list(extra)


# ---------------------------------------------------------------------------------------------


def part_planner_kill(a, procs):
    dom, prefix = str(a.domain), f"kill{os.getpid()}/"
    mapfile = os.path.join(a.repo, "config", "maps", "petrochem.yaml")
    slow_cfg = os.path.join(a.work, "hopeless.yaml")
    open(slow_cfg, "w").write(HOPELESS_SEARCH)
    planner_args = [os.path.join(a.dds_bin, "ffrs_planner"), "--config", slow_cfg, "--domain", dom,
                    "--prefix", prefix]
    procs.start([os.path.join(a.dds_bin, "ffrs_map_pub"), mapfile, "--domain", dom, "--prefix",
                 prefix], "map_pub.log")
    planner = procs.start(planner_args, "planner1.log")
    check(wait_log(os.path.join(a.work, "planner1.log"), "map accepted"), "planner has the map")
    # The slow query, with a long budget and a long requester timeout; the planner is killed
    # once it is planning it: it has used 1 s of CPU on it.
    t0 = time.monotonic()
    goal = procs.start(goal_cmd(a, dom, prefix, SLOW_START, SLOW_GOAL,
                                ["--time-budget", "50", "--timeout", "90", "--id", "lost-1"]),
                       "goal_lost.log")
    busy = wait_busy(planner.pid, 1.0)
    check(busy and planner.poll() is None and goal.poll() is None,
          "planner busy planning the slow query (1 s of CPU used), requester waiting")
    planner.send_signal(signal.SIGKILL)
    planner.wait()
    t_kill = time.monotonic()
    log1 = open(os.path.join(a.work, "planner1.log")).read()
    check("[lost-1]" not in log1, "the request had not been answered when the planner was killed")
    # Restart at once: the new planner never saw the lost request.
    planner2 = procs.start(planner_args, "planner2.log")
    try:
        rc = goal.wait(60)
    except subprocess.TimeoutExpired:
        rc = None
    t_end = time.monotonic()
    out = open(os.path.join(a.work, "goal_lost.log")).read()
    print(out)
    check(rc == 3 and "status: timeout" in out and "disappeared" in out,
          f"requester of the lost request ends with status timeout, exit code 3 (rc={rc}), "
          f"{t_end - t_kill:.1f} s after the kill ({t_end - t0:.1f} s after the request)")
    # The restarted planner got the map again (transient local) and plans the next goal.
    path_csv = os.path.join(a.work, "after_restart.csv")
    start, goal_pose = (20.0, 10.0, 90.0), (150.0, 40.0, 0.0)
    r = subprocess.run(goal_cmd(a, dom, prefix, start, goal_pose,
                                ["--timeout", "60", "--path-out", path_csv, "--id", "next-1"]),
                       capture_output=True, text=True)
    print(r.stdout, r.stderr)
    log2 = open(os.path.join(a.work, "planner2.log")).read()
    check("map accepted" in log2, "restarted planner received the map again (transient local)")
    check(r.returncode == 0 and "status: ok" in r.stdout, "restarted planner plans the next goal")
    if r.returncode == 0:
        err = path_problem(read_map(mapfile), load_path_csv(path_csv), start, goal_pose)
        check(err is None, f"its path is valid on the map ({err})")
    # Without any planner, the requester times out with the same status instead of hanging.
    planner2.send_signal(signal.SIGTERM)
    check(planner2.wait(10) == 0, "restarted planner exits cleanly on SIGTERM")
    r = subprocess.run(goal_cmd(a, dom, prefix, start, goal_pose, ["--timeout", "3"]),
                       capture_output=True, text=True, timeout=30)
    check(r.returncode == 3 and "timeout" in r.stdout,
          f"no planner at all: exit code 3 with timeout ({r.stdout.strip()})")


# ---------------------------------------------------------------------------------------------


def read_probe(path):
    """{topic: [(stamp, n, hash), ...]}, plus statuses [(id, state, reason)]."""
    plans, statuses = {}, []
    for line in open(path).read().splitlines():
        f = line.split()
        if not f:
            continue
        if f[0] == "path":
            plans.setdefault(f[1], []).append((f[3], f[5], f[7]))
        elif f[0] == "schedule":
            plans.setdefault("schedule", []).append((f[2], f[6], f[8], f[4]))
        elif f[0] == "status":
            statuses.append((f[1], f[2], " ".join(f[3:])))
    return plans, statuses


def probe_once(a, dom, prefix, log, procs, duration=15):
    """A late-starting robot: waits for one sample on each of the 5 plan topics."""
    p = procs.start([a.probe, "--domain", dom, "--prefix", prefix, "--count", "5", "--statuses",
                     "1", "--duration", str(duration)], log)
    p.wait(duration + 10)
    return read_probe(os.path.join(a.work, log))


def plan_topics(a):
    """The coordinator's five latched outputs as faults_probe labels them: the four route
    topics by name (from the topic table), and its schedule line."""
    t = a.topics
    return [t.shooter_plan, t.hose_plan, t.hose_rollback_plan, t.hose_laid_hose, "schedule"]


def coordinator_with_state(a, procs, name, prefix):
    """A fresh state file (and ledger and log) NAME.*, a map publisher and a coordinator using
    them; returns (command line to start it again, the running process)."""
    dom = str(a.domain)
    state = os.path.join(a.work, name + ".state")
    for f in (state, state + ".missions", os.path.join(a.work, name + "_coordinator.log")):
        if os.path.exists(f):
            os.remove(f)
    cfg = os.path.join(a.work, name + ".yaml")
    text = open(os.path.join(a.repo, "config", "coordinator.yaml")).read()
    text, n = re.subn(r"(?m)^state_file:.*$", f"state_file: {state}", text)
    check(n == 1, "config/coordinator.yaml has the state_file key")
    open(cfg, "w").write(text)
    coord_args = [os.path.join(a.fleet_bin, "ffrs_coordinator"), "--config", cfg, "--domain", dom,
                  "--prefix", prefix]
    procs.start([os.path.join(a.dds_bin, "ffrs_map_pub"),
                 os.path.join(a.repo, "config", "maps", "petrochem.yaml"), "--domain", dom,
                 "--prefix", prefix], name + "_map_pub.log")
    return coord_args, procs.start(coord_args, name + "_coordinator.log", "a")


def part_coordinator(a, procs):
    dom, prefix = str(a.domain), f"coord{os.getpid()}/"
    state = os.path.join(a.work, "coord.state")
    coord_args, coord = coordinator_with_state(a, procs, "coord", prefix)
    time.sleep(1.0)
    mission = [os.path.join(a.fleet_bin, "ffrs_mission"), "--domain", dom, "--prefix", prefix,
               "--shooter-pose", "12,14,0", "--hose-pose", "4,14,0", "--timeout", "60",
               "--id", "m1", "--target", "120,15,0", "--source", "10,5"]
    r = subprocess.run(mission, capture_output=True, text=True)
    print(r.stdout, r.stderr)
    check(r.returncode == 0 and "state: planned" in r.stdout, "mission m1 planned")
    check(os.path.exists(state), "state file written after the plan")
    before, _ = probe_once(a, dom, prefix, "probe_before.log", procs)
    check(all(len(before.get(t, [])) == 1 for t in plan_topics(a)),
          f"a late robot receives all 5 plans before any restart ({sorted(before)})")
    check(before.get("schedule", [("", "", "", "")])[0][3] == "m1", "the schedule is mission m1's")
    # A robot that stays up across both restarts: records everything published.
    watcher = procs.start([a.probe, "--domain", dom, "--prefix", prefix, "--duration", "600"],
                          "probe_watch.log")
    time.sleep(1.0)
    for how, sig in (("SIGKILL", signal.SIGKILL), ("SIGTERM", signal.SIGTERM)):
        coord.send_signal(sig)
        rc = coord.wait(15)
        if sig == signal.SIGTERM:
            check(rc == 0, "coordinator exits cleanly on SIGTERM")
        coord = procs.start(coord_args, "coord_coordinator.log", "a")
        after, statuses = probe_once(a, dom, prefix, f"probe_after_{how}.log", procs)
        same = all(after.get(t) == before.get(t) for t in plan_topics(a))
        check(same, f"after a {how} restart a late robot receives the same plans, bit for bit "
                    f"(time stamps and content hashes)")
        if not same:
            print("before:", before, "\nafter:", after)
        check(any(s[0] == "m1" and s[1] == "planned" and "restored" in s[2] for s in statuses),
              f"after the {how} restart m1's status is planned (restored from the state file)")
    # The same mission sent again is answered from the published plan, not planned again.
    r = subprocess.run(mission, capture_output=True, text=True)
    print(r.stdout)
    log = open(os.path.join(a.work, "coord_coordinator.log")).read()
    check(r.returncode == 0 and "[m1] planned: already planned" in log,
          "m1 sent again after the restarts: answered 'already planned', not re-planned")
    time.sleep(1.0)
    watcher.send_signal(signal.SIGTERM)
    watcher.wait(10)
    seen, _ = read_probe(os.path.join(a.work, "probe_watch.log"))
    distinct = {t: sorted(set(seen.get(t, []))) for t in plan_topics(a)}
    check(all(v == before.get(t) for t, v in distinct.items()),
          "a robot up across both restarts never receives a plan other than m1's "
          f"({ {t: len(seen.get(t, [])) for t in plan_topics(a)} } samples, all identical)")
    # A newer mission still supersedes the restored one and is planned normally.
    r = subprocess.run(mission[:-6] + ["--id", "m2", "--target", "100,15,0", "--source", "10,5"],
                       capture_output=True, text=True)
    check(r.returncode == 0 and "state: planned" in r.stdout, "a new mission m2 is planned")
    log = open(os.path.join(a.work, "coord_coordinator.log")).read()
    check("[m1] superseded" in log, "m1 superseded by m2")
    after_m2, _ = probe_once(a, dom, prefix, "probe_m2.log", procs)
    check(after_m2.get("schedule", [("", "", "", "")])[0][3] == "m2",
          "late robots now get m2's plans")
    # A corrupt state file: reported, ignored, the coordinator serves.
    coord.send_signal(signal.SIGTERM)
    coord.wait(15)
    open(state, "w").write("ffrs_coordinator_state 1\nmission m9\ncurrent 1\nstamp x\n")
    coord = procs.start(coord_args, "coordinator_corrupt.log")
    r = subprocess.run(mission[:-6] + ["--id", "m3", "--target", "100,15,0", "--source", "10,5"],
                       capture_output=True, text=True)
    log = open(os.path.join(a.work, "coordinator_corrupt.log")).read()
    check("no stamp line" in log and "ignored" in log,
          "a corrupt state file is reported with its defect and ignored")
    check(r.returncode == 0 and "state: planned" in r.stdout,
          "the coordinator with a corrupt state file still plans missions")


def part_coordinator_kills(a, procs):
    """20 missions in a row, the coordinator SIGKILLed at 10 random moments and started again:
    every mission ends with a final status, none is planned twice, no superseded route is
    published again."""
    dom, prefix = str(a.domain), f"kills{os.getpid()}/"
    coord_args, coord = coordinator_with_state(a, procs, "kills", prefix)
    watcher = procs.start([a.probe, "--domain", dom, "--prefix", prefix, "--duration", "900"],
                          "kills_watch.log")
    time.sleep(1.0)
    rng = random.Random(20261220)
    kills = set(rng.sample(range(20), 10))
    targets = ["120,15,0", "100,15,0", "140,15,0", "90,40,90"]
    results = {}
    for i in range(20):
        mid = f"k{i}"
        cmd = [os.path.join(a.fleet_bin, "ffrs_mission"), "--domain", dom, "--prefix", prefix,
               "--shooter-pose", "12,14,0", "--hose-pose", "4,14,0", "--timeout", "40", "--id",
               mid, "--target", targets[i % len(targets)], "--source", "10,5"]
        m = procs.start(cmd, f"kills_mission_{i}.log")
        if i in kills:
            # A random moment of the mission's life: before it reaches the coordinator, while it
            # is held or planned (a few tens of ms), or after its outcome.
            time.sleep(rng.uniform(0.0, 0.6))
            coord.send_signal(signal.SIGKILL)
            coord.wait(15)
            coord = procs.start(coord_args, "kills_coordinator.log", "a")
        try:
            results[mid] = m.wait(90)
        except subprocess.TimeoutExpired:
            results[mid] = None
    def kill_while_held(mid, log, timeout):
        """Sends mission `mid` without robot poses (a restarted coordinator has none until a
        client sends them), SIGKILLs the coordinator once it holds the mission; returns the
        ffrs_mission process."""
        p = procs.start([os.path.join(a.fleet_bin, "ffrs_mission"), "--domain", dom, "--prefix",
                         prefix, "--timeout", str(timeout), "--id", mid, "--target", "120,15,0",
                         "--source", "10,5"], log)
        check(wait_log(os.path.join(a.work, "kills_coordinator.log"), f"[{mid}] accepted: held",
                       30), f"kills: mission {mid} held, waiting for the robots' poses")
        coord.send_signal(signal.SIGKILL)
        coord.wait(15)
        return p

    # One kill at a known moment: a mission held when the process dies.
    held = kill_while_held("kH", "kills_mission_held.log", 40)
    coord = procs.start(coord_args, "kills_coordinator.log", "a")
    try:
        results["kH"] = held.wait(60)
    except subprocess.TimeoutExpired:
        results["kH"] = None
    # Every mission sent again once, after the last restart: a planned one is never planned
    # again, a lost one may be.
    for i in list(range(20)) + ["H"]:
        subprocess.run([os.path.join(a.fleet_bin, "ffrs_mission"), "--domain", dom, "--prefix",
                        prefix, "--shooter-pose", "12,14,0", "--hose-pose", "4,14,0",
                        "--timeout", "40", "--id", f"k{i}", "--target",
                        targets[(i + 1) % len(targets)] if i != "H" else "100,15,0",
                        "--source", "10,5"], capture_output=True, text=True, timeout=90)
    time.sleep(1.0)
    watcher.send_signal(signal.SIGTERM)
    watcher.wait(10)
    lines = open(os.path.join(a.work, "kills_watch.log")).read().splitlines()
    final = {}
    stamps, superseded_at, late_routes, fresh_plans = {}, {}, [], {}
    for k, line in enumerate(lines):
        f = line.split()
        if not f:
            continue
        if f[0] == "status":
            final[f[1]] = f[2]
            reason = " ".join(f[3:])
            if f[2] == "superseded":
                superseded_at.setdefault(f[1], k)
            if f[2] == "planned" and "restored" not in reason and "already planned" not in reason:
                fresh_plans[f[1]] = fresh_plans.get(f[1], 0) + 1
        elif f[0] == "schedule":
            stamps.setdefault(f[4], set()).add(f[2])
            if f[4] in superseded_at and k > superseded_at[f[4]]:
                late_routes.append(line)
    ids = [f"k{i}" for i in range(20)] + ["kH"]
    missing = [i for i in ids if final.get(i) not in ("planned", "rejected", "superseded")]
    check(not missing, f"kills: every one of the 21 missions ended with a final status "
                       f"({len(ids) - len(missing)} of 21; without: {missing})")
    twice = {i: n for i, n in fresh_plans.items() if n > 1}
    twice.update({i: len(v) for i, v in stamps.items() if len(v) > 1})
    check(not twice, f"kills: no mission planned twice ({twice or 'none'}; "
                     f"{sum(1 for v in fresh_plans.values() if v)} planned)")
    check(not late_routes, f"kills: no superseded mission's routes published afterwards "
                           f"({late_routes[:3]})")
    log = open(os.path.join(a.work, "kills_coordinator.log")).read()
    gone = [i for i, r in results.items() if r == 3]
    lost = sorted(set(re.findall(r"\[(k\w+)\] rejected: lost: the coordinator stopped", log)))
    print("ffrs_mission exit codes:", results, "lost:", lost)
    held_out = open(os.path.join(a.work, "kills_mission_held.log")).read()
    check("kH" in lost and (results.get("kH") == 3 or
                            (results.get("kH") == 1 and "reason: lost" in held_out)),
          f"kills: the held mission is answered 'lost' after the restart, and its ffrs_mission "
          f"ends with that answer or notices the coordinator vanish (exit {results.get('kH')})")
    # A mission written while only the killed coordinator (its lease not yet expired) was
    # matched reaches nobody: its ffrs_mission says so and exits 3; sent again, it is served.
    def mission_log(i):
        return os.path.join(a.work, "kills_mission_held.log" if i == "kH"
                            else f"kills_mission_{i[1:]}.log")
    told = all("the coordinator disappeared" in open(mission_log(i)).read() for i in gone)
    check(told, f"kills: every ffrs_mission whose coordinator vanished says so ({gone})")
    check(all(r in (0, 1, 3) for r in results.values()),
          f"kills: every ffrs_mission ended (planned 0, rejected 1, coordinator gone 3: {gone})")
    replanned = [i for i in lost if final.get(i) == "planned"]
    check(all(f"[{i}] planned" in log.split(f"[{i}] rejected: lost")[-1] for i in replanned),
          f"kills: a lost mission sent again is planned ({replanned})")
    # A coordinator killed for good while a mission waits: ffrs_mission notices it vanish
    # (its DDS lease, 10 s) instead of waiting for its own 60 s timeout.
    coord.send_signal(signal.SIGTERM)
    coord.wait(15)
    coord = procs.start(coord_args, "kills_coordinator.log", "a")  # fresh: no robot poses yet
    t0 = time.monotonic()
    last = kill_while_held("kZ", "kills_mission_vanish.log", 60)
    try:
        rc = last.wait(45)
    except subprocess.TimeoutExpired:
        rc = None
    out = open(os.path.join(a.work, "kills_mission_vanish.log")).read()
    check(rc == 3 and "the coordinator disappeared" in out,
          f"kills: ffrs_mission notices the vanished coordinator, exit 3 after "
          f"{time.monotonic() - t0:.1f} s ({out.strip()[-160:]})")


def part_map_sources(a, procs):
    """Two map publishers with different maps: whatever order a (re)started planner receives
    them in, it uses the newer one (header stamp) and says that the two disagree."""
    dom, prefix = str(a.domain), f"mapsrc{os.getpid()}/"
    mapfile = os.path.join(a.repo, "config", "maps", "petrochem.yaml")
    new = read_map(mapfile)
    block_rect(new, *WALL)
    new_yaml = os.path.join(a.work, "petrochem_blocked.yaml")
    write_map(new, new_yaml)
    procs.start([os.path.join(a.dds_bin, "ffrs_map_pub"), mapfile, "--domain", dom, "--prefix",
                 prefix], "src_old.log")
    time.sleep(1.0)
    newer = procs.start([a.probe, "--publish-map", new_yaml, "--domain", dom, "--prefix", prefix],
                        "src_new.log")
    # A planner that sees the old map first, then the update from the second publisher.
    planner = procs.start([os.path.join(a.dds_bin, "ffrs_planner"), "--domain", dom, "--prefix",
                           prefix], "src_planner0.log")
    check(wait_log(os.path.join(a.work, "src_new.log"), "ready"), "second publisher ready")
    check(wait_log(os.path.join(a.work, "src_planner0.log"), "map accepted"),
          "planner has the first map")
    newer.send_signal(signal.SIGUSR1)
    check(wait_log(os.path.join(a.work, "src_planner0.log"), "newer header stamp is used"),
          "the second, different map is used and reported as coming from another writer")
    planner.send_signal(signal.SIGTERM)
    planner.wait(15)
    # Restarted planners get both maps (transient local) in either order: always the newer.
    for k in range(1, 5):
        name = f"src_planner{k}.log"
        planner = procs.start([os.path.join(a.dds_bin, "ffrs_planner"), "--domain", dom,
                               "--prefix", prefix], name)
        # Both maps are delivered (transient local) once both writers are discovered, which
        # may be a second or more apart: plan once the planner has seen both.
        end = time.monotonic() + 30
        both = False
        while not both and time.monotonic() < end:
            log = open(os.path.join(a.work, name)).read()
            both = "newer header stamp is used" in log or "map not used: older" in log
            time.sleep(0.05)
        check(both, f"restart {k}: the planner received both maps ({name})")
        out_csv = os.path.join(a.work, f"src_path{k}.csv")
        r = subprocess.run(goal_cmd(a, dom, prefix, SLOW_START, SLOW_GOAL,
                                    ["--timeout", "60", "--path-out", out_csv, "--id",
                                     f"src-{k}"]), capture_output=True, text=True)
        log = open(os.path.join(a.work, name)).read()
        reported = ("newer header stamp is used" in log or "map not used: older" in log)
        check(reported, f"restart {k}: the two maps are reported as different ({name})")
        if r.returncode == 0:
            err = path_problem(new, load_path_csv(out_csv), SLOW_START, SLOW_GOAL)
            check(err is None, f"restart {k}: planned on the newer map ({err})")
        else:
            check(False, f"restart {k}: the goal is planned ({r.stdout.strip()[-200:]})")
        planner.send_signal(signal.SIGTERM)
        planner.wait(15)


# ---------------------------------------------------------------------------------------------


def part_map_update(a, procs):
    dom, prefix = str(a.domain), f"mapupd{os.getpid()}/"
    mapfile = os.path.join(a.repo, "config", "maps", "petrochem.yaml")
    slow_cfg = os.path.join(a.work, "slow.yaml")
    open(slow_cfg, "w").write(SLOW_SEARCH)
    old = read_map(mapfile)
    new = read_map(mapfile)
    block_rect(new, *WALL)
    new_yaml = os.path.join(a.work, "petrochem_blocked.yaml")
    write_map(new, new_yaml)
    # The old map's path crosses the wall (so a plan made on the old map would be wrong).
    procs.start([os.path.join(a.dds_bin, "ffrs_map_pub"), mapfile, "--domain", dom,
                           "--prefix", prefix], "map_pub_old.log")
    planner = procs.start([os.path.join(a.dds_bin, "ffrs_planner"), "--config", slow_cfg,
                           "--domain", dom, "--prefix", prefix], "planner.log")
    check(wait_log(os.path.join(a.work, "planner.log"), "map accepted"), "planner has the map")
    path_old = os.path.join(a.work, "path_old.csv")
    r = subprocess.run(goal_cmd(a, dom, prefix, SLOW_START, SLOW_GOAL,
                                ["--time-budget", "50", "--timeout", "90", "--path-out", path_old,
                                 "--id", "on-old-map"]), capture_output=True, text=True)
    print(r.stdout)
    check(r.returncode == 0, "the slow query is planned on the old map")
    m = re.search(r"time: planner ([0-9.]+) ms", r.stdout)
    t_plan = float(m.group(1)) / 1000 if m else 0
    check(t_plan > 0.3, f"it takes long enough to be hit by a map update ({t_plan:.1f} s)")
    if r.returncode == 0:
        err = path_problem(new, load_path_csv(path_old), SLOW_START, SLOW_GOAL)
        check(err is not None, f"the old map's path collides with the updated map ({err})")
    # Again, with the update published while the plan runs: a publisher that is up and matched
    # beforehand publishes the updated map the moment it gets SIGUSR1, which is sent once the
    # planner has used 0.1 s of CPU on the request.
    pub_new = procs.start([a.probe, "--publish-map", new_yaml, "--domain", dom, "--prefix", prefix],
                          "map_pub_new.log")
    check(wait_log(os.path.join(a.work, "map_pub_new.log"), "ready"), "update publisher ready")
    out_csv = os.path.join(a.work, "path_during_update.csv")
    goal = procs.start(goal_cmd(a, dom, prefix, SLOW_START, SLOW_GOAL,
                                ["--time-budget", "50", "--timeout", "120", "--path-out", out_csv,
                                 "--id", "during-update"]), "goal_during.log")
    check(wait_busy(planner.pid, 0.1), "planner busy with the request")
    pub_new.send_signal(signal.SIGUSR1)
    try:
        rc = goal.wait(110)
    except subprocess.TimeoutExpired:
        rc = None
    out = open(os.path.join(a.work, "goal_during.log")).read()
    print(out)
    log = open(os.path.join(a.work, "planner.log")).read()
    accepted = [m.start() for m in re.finditer("map accepted", log)]
    i_answer = log.find("[during-update]")
    check(len(accepted) == 2 and 0 < accepted[1] < i_answer,
          "the update was accepted while the request was being planned (before its answer)")
    if rc == 0:
        err = path_problem(new, load_path_csv(out_csv), SLOW_START, SLOW_GOAL)
        check(err is None, f"the path planned during the update is valid on the NEW map ({err})")
    else:
        check(rc == 1 and "reason:" in out, f"or the request is rejected with a reason (rc={rc})")
    check(planner.poll() is None, "planner still running")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--part", required=True,
                    choices=["planner_kill", "coordinator", "coordinator_kills", "map_update",
                             "map_sources"])
    ap.add_argument("--dds-bin", required=True)
    ap.add_argument("--fleet-bin", required=True)
    ap.add_argument("--repo", required=True)
    ap.add_argument("--probe", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--domain", type=int, required=True)
    a = ap.parse_args()
    os.makedirs(a.work, exist_ok=True)
    for var in ("CYCLONEDDS_URI", "FASTRTPS_DEFAULT_PROFILES_FILE"):
        check(var in os.environ, f"{var} is set (loopback only)")
    a.topics = ffrs_topic_table.load(a.dds_bin)
    procs = Procs(a.work)
    try:
        {"planner_kill": part_planner_kill, "coordinator": part_coordinator,
         "coordinator_kills": part_coordinator_kills, "map_sources": part_map_sources,
         "map_update": part_map_update}[a.part](a, procs)
    finally:
        procs.stop_all()
    if FAILURES:
        print(f"{len(FAILURES)} failures")
        return 1
    print(f"all {a.part} fault tests passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
