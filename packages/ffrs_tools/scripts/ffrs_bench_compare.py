#!/usr/bin/env python3
"""Compares ffrs_bench runs of one problem on the queries that every run solved.

A mean over "valid paths" moves with the set of queries solved: on public-congested one query
whose path is 3.5 times its Dubins distance, solved by one run and lost by another (a timeout),
moves the mean length ratio by about 0.01, as much as the settings being compared. This tool
reads the summary.csv of a base run and of other runs (ffrs_bench --out folders, the same
queries) and prints, per run against the base:

- queries solved (status ok), and the ids lost and won against the base;
- on the queries both solved: the total path length over the base's (sum / sum), the mean and
  the largest per-query length ratio, the share of paths with clearance under 0.5 m (the bench
  README's ladder, collision-free paths only) in the base and the run (nan for a run whose
  summary has no clearance_m column, e.g. of an older build);
- time p50 / p99 [ms] over all queries (as ffrs_bench's table, linear interpolation) and over
  the common ones.

  ffrs_bench_compare.py BASE_DIR RUN_DIR [RUN_DIR...]

Exit status 0; 2 on unreadable or mismatched input (missing columns, different query ids).
"""
import csv
import math
import os
import sys

REQUIRED = ("id", "status", "time_ms", "length_m")  # clearance_m when present


class InputError(Exception):
    pass


def read_run(folder):
    path = os.path.join(folder, "summary.csv")
    try:
        with open(path, newline="") as f:
            reader = csv.DictReader(f)
            missing = [c for c in REQUIRED if c not in (reader.fieldnames or [])]
            if missing:
                raise InputError(f"{path}: missing column(s) {', '.join(missing)}")
            rows = {}
            for r in reader:
                if r["id"] in rows:
                    raise InputError(f"{path}: query id {r['id']} appears twice")
                try:
                    time_ms = float(r["time_ms"])
                    length = float(r["length_m"]) if r["length_m"] else 0.0
                except ValueError as e:
                    raise InputError(f"{path}: query {r['id']}: {e}") from None
                clearance = r.get("clearance_m")
                rows[r["id"]] = {
                    "ok": r["status"] == "ok" and length > 0.0,
                    "time": time_ms,
                    "length": length,
                    "clearance": float(clearance) if clearance else None,
                }
    except OSError as e:
        raise InputError(f"{path}: {e.strerror}") from None
    if not rows:
        raise InputError(f"{path}: no queries")
    return rows


def quantile(values, q):
    """Linear interpolation between order statistics (ffrs_bench's definition)."""
    if not values:
        return float("nan")
    v = sorted(values)
    h = (len(v) - 1) * q
    lo = int(math.floor(h))
    hi = min(lo + 1, len(v) - 1)
    return v[lo] + (h - lo) * (v[hi] - v[lo])


def share_under(rows, ids, limit=0.5):
    """Share [%] of the collision-free paths among `ids` whose clearance is under `limit` [m]."""
    c = [rows[k]["clearance"] for k in ids if rows[k]["clearance"] is not None]
    return 100.0 * sum(x < limit for x in c) / len(c) if c else float("nan")  # nan: no column


def compare(base, run):
    """Figures of `run` against `base` (dicts from read_run with the same ids)."""
    if set(base) != set(run):
        raise InputError("the runs have different query ids (not the same problem?)")
    ids = sorted(base, key=lambda k: (len(k), k))
    common = [k for k in ids if base[k]["ok"] and run[k]["ok"]]
    ratios = [run[k]["length"] / base[k]["length"] for k in common]
    total_base = sum(base[k]["length"] for k in common)
    total_run = sum(run[k]["length"] for k in common)
    return {
        "queries": len(ids),
        "solved": sum(run[k]["ok"] for k in ids),
        "common": len(common),
        "lost": [k for k in ids if base[k]["ok"] and not run[k]["ok"]],
        "won": [k for k in ids if run[k]["ok"] and not base[k]["ok"]],
        "length_total": total_run / total_base if total_base > 0 else float("nan"),
        "length_mean": sum(ratios) / len(ratios) if ratios else float("nan"),
        "length_max": max(ratios) if ratios else float("nan"),
        "under_half_base": share_under(base, common),
        "under_half": share_under(run, common),
        "p50": quantile([run[k]["time"] for k in ids], 0.50),
        "p99": quantile([run[k]["time"] for k in ids], 0.99),
        "p50_common": quantile([run[k]["time"] for k in common], 0.50),
        "p99_common": quantile([run[k]["time"] for k in common], 0.99),
    }


def pct(v):
    return "n/a" if math.isnan(v) else f"{v:.1f} %"


def listed(ids, n=12):
    return "-" if not ids else " ".join(ids[:n]) + (f" (+{len(ids) - n})" if len(ids) > n else "")


def main(argv):
    if len(argv) < 3:
        print("usage: ffrs_bench_compare.py BASE_DIR RUN_DIR [RUN_DIR...]", file=sys.stderr)
        return 2
    try:
        base = read_run(argv[1])
        runs = [(d, read_run(d)) for d in argv[2:]]
        base_self = compare(base, base)
        print(f"base {argv[1]}: {base_self['solved']} of {base_self['queries']} solved, "
              f"time p50 / p99 {base_self['p50']:.2f} / {base_self['p99']:.1f} ms")
        for d, run in runs:
            c = compare(base, run)
            print(f"{d}: {c['solved']} of {c['queries']} solved; lost {listed(c['lost'])}; "
                  f"won {listed(c['won'])}")
            print(f"  on the {c['common']} queries both solved: length {c['length_total']:.4f} "
                  f"of the base's in total, per query mean {c['length_mean']:.4f}, "
                  f"max {c['length_max']:.3f}; clearance < 0.5 m {pct(c['under_half'])} "
                  f"(base {pct(c['under_half_base'])})")
            print(f"  time p50 / p99 {c['p50']:.2f} / {c['p99']:.1f} ms (common queries "
                  f"{c['p50_common']:.2f} / {c['p99_common']:.1f} ms)")
    except InputError as e:
        print(f"ffrs_bench_compare: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
