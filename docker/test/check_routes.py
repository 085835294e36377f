#!/usr/bin/env python3
"""Checks routes received over DDS from the containerised deployment (scripts/test_containers.sh).

Each route is a CSV `seq,x,y,yaw` (ffrs_mission --out, ffrs_goal --path-out; yaw in rad) and is
checked independently of the planner's own validation:
  - at least 2 points, every segment 0 < length <= --max-spacing (m), no reverse segment;
  - curvature at every interior point <= --kappa-max (1/m): turning angle between the two
    segments around the point over the preceding segment (the bench README formula), and the
    Menger curvature of the three points;
  - --start / --end x,y,yaw_deg: the first / last pose within --pos-tol (m) and, for the
    heading, both the pose's yaw and the end segment's direction within --yaw-tol (rad);
  - --behind FILE: the route ends behind the last pose of FILE (the hose robot behind the
    shooter), between --gap-min and --gap-max metres away.
Prints one line per check and exits 1 when any check fails, 2 for unreadable input.
"""
import argparse
import csv
import math
import sys


def load(path):
    try:
        with open(path) as f:
            rows = list(csv.DictReader(f))
        return [(float(r["x"]), float(r["y"]), float(r["yaw"])) for r in rows]
    except (OSError, KeyError, ValueError) as e:
        print(f"check_routes: cannot read {path}: {e}", file=sys.stderr)
        sys.exit(2)


def pose_arg(text):
    parts = text.split(",")
    if len(parts) != 3:
        raise argparse.ArgumentTypeError(f"expected x,y,yaw_deg, got '{text}'")
    x, y, yaw = (float(p) for p in parts)
    return x, y, math.radians(yaw)


def angle_diff(a, b):
    return abs(math.atan2(math.sin(a - b), math.cos(a - b)))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("csv")
    ap.add_argument("--name", default=None)
    ap.add_argument("--kappa-max", type=float, default=0.2, help="[1/m]")
    ap.add_argument("--max-spacing", type=float, default=1.0, help="[m]")
    ap.add_argument("--start", type=pose_arg, help="x,y,yaw_deg")
    ap.add_argument("--end", type=pose_arg, help="x,y,yaw_deg")
    ap.add_argument("--pos-tol", type=float, default=0.1, help="[m]")
    ap.add_argument("--yaw-tol", type=float, default=0.1, help="[rad]")
    ap.add_argument("--behind", help="CSV of the route this one must end behind")
    ap.add_argument("--gap-min", type=float, default=3.5, help="[m]")
    ap.add_argument("--gap-max", type=float, default=30.0, help="[m]")
    a = ap.parse_args()
    name = a.name or a.csv
    pts = load(a.csv)
    failures = []

    def check(cond, msg):
        print(("ok: " if cond else "FAIL: ") + f"{name}: {msg}", flush=True)
        if not cond:
            failures.append(msg)

    check(len(pts) >= 2, f"{len(pts)} points")
    if len(pts) < 2:
        return 1
    seg = [math.dist(pts[i][:2], pts[i + 1][:2]) for i in range(len(pts) - 1)]
    check(min(seg) > 0 and max(seg) <= a.max_spacing + 1e-9,
          f"spacing in (0, {a.max_spacing}] m (min {min(seg):.3f}, max {max(seg):.3f})")
    reverse = [i for i in range(len(pts) - 1)
               if (pts[i + 1][0] - pts[i][0]) * math.cos(pts[i][2]) +
               (pts[i + 1][1] - pts[i][1]) * math.sin(pts[i][2]) <= 0]
    check(not reverse, f"no reverse segment ({len(reverse)} found)")
    k_turn, k_menger, worst = 0.0, 0.0, -1
    for i in range(1, len(pts) - 1):
        ax, ay = pts[i][0] - pts[i - 1][0], pts[i][1] - pts[i - 1][1]
        bx, by = pts[i + 1][0] - pts[i][0], pts[i + 1][1] - pts[i][1]
        la, lb = math.hypot(ax, ay), math.hypot(bx, by)
        lc = math.dist(pts[i - 1][:2], pts[i + 1][:2])
        if la <= 0 or lb <= 0:
            continue
        turn = math.atan2(abs(ax * by - ay * bx), ax * bx + ay * by) / la
        menger = 2.0 * abs(ax * by - ay * bx) / (la * lb * lc) if lc > 0 else math.inf
        if max(turn, menger) > max(k_turn, k_menger):
            worst = i
        k_turn, k_menger = max(k_turn, turn), max(k_menger, menger)
    check(k_turn <= a.kappa_max and k_menger <= a.kappa_max,
          f"curvature <= {a.kappa_max} 1/m at every point (turning-angle max {k_turn:.4f}, "
          f"Menger max {k_menger:.4f}, worst point {worst})")
    for label, want, p, q in (("start", a.start, pts[0], pts[1]), ("end", a.end, pts[-1], pts[-2])):
        if want is None:
            continue
        d = math.dist(p[:2], want[:2])
        seg_dir = math.atan2(p[1] - q[1], p[0] - q[0]) if label == "end" else \
            math.atan2(q[1] - p[1], q[0] - p[0])
        e_yaw, e_seg = angle_diff(p[2], want[2]), angle_diff(seg_dir, want[2])
        check(d <= a.pos_tol, f"{label} ({p[0]:.3f}, {p[1]:.3f}) within {a.pos_tol} m of "
              f"({want[0]}, {want[1]}): {d:.4f} m")
        check(e_yaw <= a.yaw_tol and e_seg <= a.yaw_tol,
              f"{label} heading within {a.yaw_tol} rad of {math.degrees(want[2]):.1f} deg "
              f"(pose yaw {e_yaw:.4f} rad, {label} segment {e_seg:.4f} rad)")
    if a.behind:
        other = load(a.behind)
        lead = other[-1]
        gap = math.dist(pts[-1][:2], lead[:2])
        along = (lead[0] - pts[-1][0]) * math.cos(lead[2]) + (lead[1] - pts[-1][1]) * math.sin(lead[2])
        check(along > 0 and a.gap_min <= gap <= a.gap_max,
              f"ends behind {a.behind}'s end, {gap:.2f} m away (in [{a.gap_min}, {a.gap_max}] m), "
              f"{along:.2f} m behind along its heading")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
