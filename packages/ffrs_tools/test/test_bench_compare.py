#!/usr/bin/env python3
"""Test of ffrs_bench_compare.py on hand-made summary.csv files with known figures."""
import importlib.util
import math
import os
import subprocess
import sys
import tempfile

FAILURES = []


def check(cond, msg):
    if not cond:
        FAILURES.append(msg)
        print("FAIL:", msg)


HEADER = "id,status,time_ms,planner_status,source,length_m,clearance_m,reason\n"


def write_run(root, name, rows, header=HEADER):
    d = os.path.join(root, name)
    os.makedirs(d)
    with open(os.path.join(d, "summary.csv"), "w") as f:
        f.write(header)
        for r in rows:
            f.write(",".join(str(x) for x in r) + "\n")
    return d


def main():
    script = sys.argv[1]
    spec = importlib.util.spec_from_file_location("bench_compare", script)
    bc = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(bc)

    with tempfile.TemporaryDirectory() as root:
        # Base: queries 0-3 solved (100, 200, 50, 80 m), 4 not. Run: loses 3, solves 4, and its
        # paths for 0-2 are 110, 200, 45 m.
        base = write_run(root, "base", [
            (0, "ok", 10.0, "ok", "smoothed", 100.0, 0.25, ""),
            (1, "ok", 20.0, "ok", "smoothed", 200.0, 1.0, ""),
            (2, "ok", 30.0, "ok", "smoothed", 50.0, 0.0, ""),
            (3, "ok", 40.0, "ok", "smoothed", 80.0, 2.0, ""),
            (4, "no_path", 50.0, "no_path", "none", 0.0, "", "enclosed"),
        ])
        run = write_run(root, "run", [
            (0, "ok", 1.0, "ok", "smoothed", 110.0, 1.0, ""),
            (1, "ok", 2.0, "ok", "smoothed", 200.0, 1.5, ""),
            (2, "ok", 3.0, "ok", "smoothed", 45.0, "", ""),  # collided: no clearance
            (3, "timeout", 4.0, "timeout", "none", 0.0, "", ""),
            (4, "ok", 5.0, "ok", "smoothed", 70.0, 0.25, ""),
        ])
        c = bc.compare(bc.read_run(base), bc.read_run(run))
        check(c["queries"] == 5 and c["solved"] == 4 and c["common"] == 3, f"counts {c}")
        check(c["lost"] == ["3"] and c["won"] == ["4"], f"lost / won {c['lost']} {c['won']}")
        check(abs(c["length_total"] - 355.0 / 350.0) < 1e-12, f"total {c['length_total']}")
        check(abs(c["length_mean"] - (1.1 + 1.0 + 0.9) / 3) < 1e-12, f"mean {c['length_mean']}")
        check(abs(c["length_max"] - 1.1) < 1e-12, f"max {c['length_max']}")
        # Common queries 0-2: base clearances 0.25, 1.0, 0.0 (2 of 3 under 0.5 m); the run's
        # 1.0, 1.5 and a collision (0 of 2).
        check(abs(c["under_half_base"] - 200.0 / 3) < 1e-9, f"base share {c['under_half_base']}")
        check(c["under_half"] == 0.0, f"run share {c['under_half']}")
        # Times 1..5 ms over all queries: p50 3, p99 4 + 0.96 (linear interpolation).
        check(abs(c["p50"] - 3.0) < 1e-12 and abs(c["p99"] - 4.96) < 1e-9,
              f"p50 / p99 {c['p50']} {c['p99']}")
        check(abs(c["p50_common"] - 2.0) < 1e-12, f"p50 common {c['p50_common']}")

        # A summary without clearance_m (an older build) compares with the shares n/a.
        old = write_run(root, "old", [(k, "ok", 1.0, 100.0) for k in range(5)],
                        header="id,status,time_ms,length_m\n")
        c2 = bc.compare(bc.read_run(base), bc.read_run(old))
        check(math.isnan(c2["under_half"]) and c2["won"] == ["4"], f"old run {c2}")

        # The command line: figures printed, exit 0; bad input, exit 2 with the reason.
        p = subprocess.run([sys.executable, script, base, run], capture_output=True, text=True)
        check(p.returncode == 0, f"exit {p.returncode}: {p.stderr}")
        check("lost 3; won 4" in p.stdout and "length 1.0143 of the base's" in p.stdout,
              f"output: {p.stdout}")
        other = write_run(root, "other", [(7, "ok", 1.0, "ok", "smoothed", 10.0, 1.0, "")])
        bad = write_run(root, "bad", [(0, "ok", 1.0)], header="id,status,time_ms\n")
        for args, why in [([base], "usage"), ([base, other], "different query ids"),
                          ([base, bad], "missing column(s) length_m"),
                          ([base, os.path.join(root, "none")], "summary.csv")]:
            p = subprocess.run([sys.executable, script] + args, capture_output=True, text=True)
            check(p.returncode == 2 and why in p.stderr, f"{why}: exit {p.returncode}, {p.stderr}")

    if FAILURES:
        print(f"{len(FAILURES)} check(s) failed")
        return 1
    print("ffrs_bench_compare: all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
