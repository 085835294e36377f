#!/usr/bin/env python3
"""End-to-end test of ffrs_plan and ffrs_bench.

Runs the tools as a user would and re-checks their output files independently of the C++
metrics code: spacing, exact ends, curvature per the bench README (turning angle over the
preceding segment, strictly <= kappa_max), no reverse segment, file formats, exit codes.
"""
import argparse
import csv
import math
import os
import re
import shutil
import subprocess
import sys

FAILURES = []


def check(cond, msg):
    if not cond:
        FAILURES.append(msg)
        print("FAIL:", msg)


def run(cmd):
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=240)
    return p.returncode, p.stdout + p.stderr


def check_path(pts, start, goal, kappa_max, label):
    check(len(pts) >= 2, f"{label}: fewer than 2 points")
    if len(pts) < 2:
        return
    check(math.dist(pts[0][:2], start[:2]) < 1e-3, f"{label}: does not start at the start")
    check(math.dist(pts[-1][:2], goal[:2]) < 1e-3, f"{label}: does not end at the goal")
    seg = [(pts[i + 1][0] - pts[i][0], pts[i + 1][1] - pts[i][1]) for i in range(len(pts) - 1)]
    for i, (dx, dy) in enumerate(seg):
        length = math.hypot(dx, dy)
        check(0 < length <= 1.0 + 1e-6, f"{label}: segment {i} has length {length}")
        yaw = pts[i][2]
        check(dx * math.cos(yaw) + dy * math.sin(yaw) > 0, f"{label}: segment {i} is reverse")
    for i in range(len(seg) - 1):
        a, b = seg[i], seg[i + 1]
        ang = math.atan2(abs(a[0] * b[1] - a[1] * b[0]), a[0] * b[0] + a[1] * b[1])
        k = ang / math.hypot(*a)
        check(k <= kappa_max, f"{label}: curvature {k:.5f} at point {i + 1}")
    last = seg[-1]
    err = abs(math.remainder(math.atan2(last[1], last[0]) - goal[2], 2 * math.pi))
    check(math.degrees(err) < 6.0, f"{label}: goal heading error {math.degrees(err):.2f} deg")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--plan", required=True)
    ap.add_argument("--bench", required=True)
    ap.add_argument("--certify", required=True)
    ap.add_argument("--sitegen", required=True)
    ap.add_argument("--map", required=True)
    ap.add_argument("--data", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--profiles", required=True)
    a = ap.parse_args()
    shutil.rmtree(a.work, ignore_errors=True)
    os.makedirs(a.work)

    # 1. ffrs_plan with its default query on the given map.
    out = os.path.join(a.work, "plan")
    rc, log = run([a.plan, "--map", a.map, "--out", out])
    check(rc == 0, f"ffrs_plan default query failed: {log}")
    if rc == 0:
        with open(os.path.join(out, "path.csv")) as f:
            rows = list(csv.DictReader(f))
        pts = [(float(r["x"]), float(r["y"]), float(r["yaw"])) for r in rows]
        check_path(pts, (20, 10, math.radians(90)), (262, 118, math.radians(-90)), 0.2, "ffrs_plan")
        svg = open(os.path.join(out, "plan.svg")).read()
        check(svg.startswith("<?xml") or "<svg" in svg[:200], "plan.svg is not an SVG")
        check("0.2 limit" in svg, "plan.svg has no curvature limit line")

    # 2. Bad input: goal inside a building, malformed pose, missing map.
    rc, log = run([a.plan, "--map", a.map, "--goal", "150,75,0", "--out", out + "_bad"])
    # (150, 75) is inside a block of the petrochem map or free: accept either a clean plan or a
    # clean status, never a crash.
    check(rc in (0, 1), f"ffrs_plan crashed on a goal query: rc={rc} {log}")
    rc, log = run([a.plan, "--map", a.map, "--goal", "0.5,75,0", "--out", out + "_bad"])
    check(rc == 1 and "goal_in_collision" in log, f"goal at the map edge not rejected: {log}")
    rc, log = run([a.plan, "--map", a.map, "--start", "1,2", "--out", out + "_bad"])
    check(rc == 2 and "three numbers" in log, f"malformed --start not rejected: {log}")
    rc, log = run([a.plan, "--map", a.map, "--goal", "nan,1,0", "--out", out + "_bad"])
    check(rc == 2 and "non-finite" in log, f"NaN goal not rejected: {log}")
    rc, log = run([a.plan, "--map", "/nonexistent/map.yaml", "--out", out + "_bad"])
    check(rc == 2 and "map" in log.lower(), f"missing map not reported: {log}")

    # 3. ffrs_bench on 30 queries: files in the bench README format, every ok path valid.
    bout = os.path.join(a.work, "bench")
    rc, log = run([a.bench, "--problem", os.path.join(a.data, "problem.yaml"),
                   "--smoother", "proposed", "--out", bout])
    check(rc == 0, f"ffrs_bench failed: {log}")
    check("erroneous paths" in log and "curvature variation" in log, "no Table 1 printed")
    if rc == 0:
        queries = {}
        with open(os.path.join(a.data, "queries.csv")) as f:
            for r in csv.DictReader(f):
                queries[int(r["id"])] = r
        with open(os.path.join(bout, "summary.csv")) as f:
            summary = list(csv.DictReader(f))
        check(len(summary) == len(queries), "summary.csv misses queries")
        check(all(s["status"] in ("ok", "no_path", "error") for s in summary), "bad status")
        paths = {}
        with open(os.path.join(bout, "paths.csv")) as f:
            for r in csv.DictReader(f):
                paths.setdefault(int(r["id"]), []).append(
                    (int(r["seq"]), float(r["x"]), float(r["y"]), float(r["yaw"])))
        ok = [int(s["id"]) for s in summary if s["status"] == "ok"]
        check(len(ok) >= 25, f"only {len(ok)} of 30 queries solved")
        check(set(ok) == set(paths), "paths.csv ids differ from ok queries")
        for qid in ok:
            q = queries[qid]
            pts = [p[1:] for p in sorted(paths[qid])]
            check([p[0] for p in sorted(paths[qid])] == list(range(len(pts))), f"seq of {qid}")
            check_path(pts, (float(q["sx"]), float(q["sy"]), float(q["syaw"])),
                       (float(q["gx"]), float(q["gy"]), float(q["gyaw"])), 0.2, f"query {qid}")
        for s in summary:
            if s["status"] != "ok":
                check(s["reason"].strip() != "", f"query {s['id']} failed without a reason")

    # 3b. ffrs_certify on that run: a verdict for every failure, and with --lower-bounds a bound
    # for every solved query that never exceeds the path's length (coarse cells: fast).
    rc, log = run([a.certify, "--problem", os.path.join(a.data, "problem.yaml"), "--run", bout,
                   "--cells", "0.2,0.2,72", "--step", "2", "--time-budget", "2",
                   "--lower-bounds"])
    check(rc == 0, f"ffrs_certify failed: {log}")
    check("feasible at most" in log, f"ffrs_certify printed no summary: {log}")
    if rc == 0:
        with open(os.path.join(bout, "certificate.csv")) as f:
            cert = list(csv.DictReader(f))
        check(len(cert) == 30, f"certificate.csv has {len(cert)} rows, not 30")
        for c in cert:
            if c["run_status"] != "ok":
                check(c["verdict"] in ("unreachable", "not_proven"), f"verdict of {c['id']}")
            elif c["verdict"] == "bounded":
                check(float(c["lower_bound_m"]) <= float(c["length_m"]) + 1e-6,
                      f"bound above the path for {c['id']}: {c}")
            else:
                check(c["verdict"] == "-", f"solved query {c['id']} got verdict {c['verdict']}")
    proven = re.search(r"proven infeasible (\d+)", log)
    # Relaxed (a smaller footprint, a tighter turn, ends within 0.5 m and 5 deg): a relaxation
    # admits more paths, so it proves at most what the exact problem proves.
    rc, rlog = run([a.certify, "--problem", os.path.join(a.data, "problem.yaml"), "--run", bout,
                    "--cells", "0.2,0.2,72", "--step", "2", "--time-budget", "2",
                    "--shrink", "0.1", "--kappa-max", "0.22", "--end-tolerance", "0.5,5"])
    check(rc == 0 and "relaxed: footprint 2.8 x 1.8 m" in rlog and "kappa_max 0.22" in rlog,
          f"ffrs_certify relaxed run failed: {rlog}")
    rproven = re.search(r"proven infeasible (\d+)", rlog)
    check(proven is not None and rproven is not None and
          int(rproven.group(1)) <= int(proven.group(1)),
          f"relaxed proofs exceed the exact ones: {log} / {rlog}")
    for bad_args, what in ((["--kappa-max", "0.1"], "--kappa-max"),
                           (["--end-tolerance", "0.5"], "--end-tolerance"),
                           (["--shrink", "1.5"], "--shrink")):
        rc, blog = run([a.certify, "--problem", os.path.join(a.data, "problem.yaml"), "--run",
                        bout] + bad_args)
        check(rc == 2 and what in blog, f"bad {what} not rejected: {blog}")
    rc, log = run([a.certify, "--problem", os.path.join(a.data, "problem.yaml"), "--run",
                   "/nonexistent"])
    check(rc == 2 and "summary.csv" in log, f"missing run not reported: {log}")
    rc, log = run([a.certify, "--problem", os.path.join(a.data, "problem.yaml"), "--run", bout,
                   "--cells", "0.1,x,9"])
    check(rc == 2 and "--cells" in log, f"bad --cells not reported: {log}")

    # 3c. ffrs_sitegen: each kind gives a problem folder ffrs_bench runs; queries are free and
    # apart; the same seed gives the same files, another seed another site.
    def sitegen(kind, seed, folder):
        return run([sys.executable, a.sitegen, "--kind", kind, "--seed", str(seed), "--queries",
                    "12", "--out", os.path.join(a.work, folder)])
    for kind in ("petrochem", "congested", "open"):
        folder = os.path.join(a.work, "site_" + kind)
        rc, log = sitegen(kind, 5, "site_" + kind)
        check(rc == 0 and "12 queries" in log, f"ffrs_sitegen {kind} failed: {log}")
        if rc != 0:
            continue
        with open(os.path.join(folder, "field.pgm"), "rb") as f:
            pgm = f.read()
        check(pgm.startswith(b"P5\n300 150\n255\n"), f"{kind}: bad PGM header {pgm[:20]}")
        pix = pgm[len(b"P5\n300 150\n255\n"):]
        occupied = pix.count(0) / len(pix)
        check(len(pix) == 300 * 150 and 0.03 < occupied < 0.5,
              f"{kind}: {len(pix)} pixels, occupied share {occupied:.3f}")
        with open(os.path.join(folder, "queries.csv")) as f:
            qs = list(csv.DictReader(f))
        check(len(qs) == 12, f"{kind}: {len(qs)} queries")
        for q in qs:
            s, g = (float(q["sx"]), float(q["sy"])), (float(q["gx"]), float(q["gy"]))
            check(math.dist(s, g) >= 10.0 and all(0 < v < 300 for v in (s[0], g[0])) and
                  all(0 < v < 150 for v in (s[1], g[1])), f"{kind}: query {q}")
        rc, log = run([a.bench, "--problem", os.path.join(folder, "problem.yaml"), "--smoother",
                       "proposed", "--out", os.path.join(a.work, "bench_" + kind)])
        # Start and goal footprints are free: no query may fail for a pose in collision.
        check(rc == 0 and "in_collision" not in open(
            os.path.join(a.work, "bench_" + kind, "summary.csv")).read(),
              f"ffrs_bench on the {kind} site failed: {log}")
    rc, _ = sitegen("open", 5, "site_open_again")
    same = lambda f: open(os.path.join(a.work, "site_open", f), "rb").read() == open(
        os.path.join(a.work, "site_open_again", f), "rb").read()
    check(rc == 0 and same("field.pgm") and same("queries.csv"), "ffrs_sitegen is not repeatable")
    rc, _ = sitegen("open", 6, "site_open_other")
    check(rc == 0 and open(os.path.join(a.work, "site_open_other", "field.pgm"), "rb").read() !=
          open(os.path.join(a.work, "site_open", "field.pgm"), "rb").read(),
          "ffrs_sitegen gives the same site for another seed")

    # 4. Vehicle profiles: the haul truck (9 m radius) plans the default query within its own
    # curvature limit; the bench tool accepts a profile; a broken profile names the key.
    tout = os.path.join(a.work, "truck")
    truck = os.path.join(a.profiles, "haul_truck.yaml")
    rc, log = run([a.plan, "--map", a.map, "--profile", truck, "--out", tout])
    check(rc == 0 and "profile: haul_truck" in log, f"ffrs_plan --profile haul_truck failed: {log}")
    if rc == 0:
        with open(os.path.join(tout, "path.csv")) as f:
            pts = [(float(r["x"]), float(r["y"]), float(r["yaw"])) for r in csv.DictReader(f)]
        check_path(pts, (20, 10, math.radians(90)), (262, 118, math.radians(-90)), 1 / 9.0,
                   "haul truck")
        check("0.1111 limit" in open(os.path.join(tout, "plan.svg")).read(),
              "truck picture does not show the truck's curvature limit")
    rc, log = run([a.bench, "--problem", os.path.join(a.data, "problem.yaml"), "--profile",
                   os.path.join(a.profiles, "water_shooter.yaml"), "--limit", "3",
                   "--out", os.path.join(a.work, "bench_profile")])
    check(rc == 0 and "profile: water_shooter" in log, f"ffrs_bench --profile failed: {log}")
    bad = os.path.join(a.work, "bad_profile.yaml")
    with open(bad, "w") as f:
        f.write("name: bad\nrobot: {kappa_max: 0.2, wheelbase: 3}\n")
    rc, log = run([a.plan, "--map", a.map, "--profile", bad, "--out", tout + "_bad"])
    check(rc == 2 and "robot.wheelbase" in log, f"bad profile not rejected by key: {log}")

    if FAILURES:
        print(f"{len(FAILURES)} failures")
        return 1
    print("all CLI checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
