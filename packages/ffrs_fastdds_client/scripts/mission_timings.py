#!/usr/bin/env python3
"""Times missions sent from Fast DDS (ffrs_fastdds_client --mission) to the real fleet
coordinator (Cyclone DDS) on loopback, and the same missions from the Cyclone tool ffrs_mission
for comparison. Starts ffrs_map_pub and ffrs_coordinator itself, stops them at the end.

  python3 packages/ffrs_fastdds_client/scripts/mission_timings.py --install install --count 20

Sets the loopback configurations of the repository when the environment has none. Prints, per
client, the wall time of the whole process (start-up, discovery, mission, routes, exit) and, for
the Fast DDS client, its own figures: discovery_ms (start to coordinator matched), status_ms
(mission written to final status received), routes_ms (mission written to all four routes
received) and the coordinator's plan time.
"""
import argparse
import os
import re
import signal
import statistics
import subprocess
import sys
import time


def pct(v, p):
    v = sorted(v)
    return v[min(len(v) - 1, int(round(p / 100.0 * (len(v) - 1))))]


def summary(name, v, unit):
    return (f"{name:<28} p50 {statistics.median(v):8.1f} {unit}  p90 {pct(v, 90):8.1f} {unit}  "
            f"max {max(v):8.1f} {unit}  (n={len(v)})")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--install", default="install", help="colcon install folder")
    ap.add_argument("--count", type=int, default=20)
    ap.add_argument("--domain", type=int, default=46)
    ap.add_argument("--mission", default="--shooter-pose 20,10,90 --hose-pose 20,4,90 "
                    "--target 170,70,45 --source 35,10")
    a = ap.parse_args()
    repo = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))
    os.environ.setdefault("CYCLONEDDS_URI", f"file://{repo}/config/cyclonedds-loopback.xml")
    os.environ.setdefault("FASTRTPS_DEFAULT_PROFILES_FILE", f"{repo}/config/fastdds-loopback.xml")
    inst = os.path.abspath(a.install)
    client = os.path.join(inst, "ffrs_fastdds_client", "bin", "ffrs_fastdds_client")
    mission_tool = os.path.join(inst, "ffrs_fleet", "bin", "ffrs_mission")
    prefix, dom = f"timing{os.getpid()}/", str(a.domain)
    common = ["--domain", dom, "--prefix", prefix, "--timeout", "60"]
    procs = [
        subprocess.Popen([os.path.join(inst, "ffrs_dds", "bin", "ffrs_map_pub"),
                          f"{repo}/config/maps/petrochem.yaml", "--domain", dom, "--prefix",
                          prefix], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL),
        subprocess.Popen([os.path.join(inst, "ffrs_fleet", "bin", "ffrs_coordinator"),
                          "--config", f"{repo}/config/coordinator.yaml"] + common[:4],
                         stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)]
    fig = {k: [] for k in ("wall_fastdds", "wall_cyclone", "discovery_ms", "status_ms",
                           "routes_ms", "plan time")}
    try:
        time.sleep(2.0)
        for i in range(a.count):
            t0 = time.monotonic()
            r = subprocess.run([client, "--mission", "--mission-id", f"f{i}"] + common +
                               a.mission.split(), capture_output=True, text=True)
            fig["wall_fastdds"].append(1000 * (time.monotonic() - t0))
            if r.returncode != 0:
                print(r.stdout, r.stderr)
                return 1
            for k in ("discovery_ms", "status_ms", "routes_ms", "plan time"):
                fig[k].append(float(re.search(r"^" + k + r": ([0-9.]+)", r.stdout, re.M).group(1)))
            t0 = time.monotonic()
            r = subprocess.run([mission_tool, "--id", f"c{i}"] + common + a.mission.split(),
                               capture_output=True, text=True)
            fig["wall_cyclone"].append(1000 * (time.monotonic() - t0))
            if r.returncode != 0:
                print(r.stdout, r.stderr)
                return 1
    finally:
        for p in procs:
            p.send_signal(signal.SIGTERM)
            p.wait(10)
    print(f"mission: {a.mission}")
    print(summary("Fast DDS client, process", fig["wall_fastdds"], "ms"))
    print(summary("  start -> coordinator found", fig["discovery_ms"], "ms"))
    print(summary("  mission -> final status", fig["status_ms"], "ms"))
    print(summary("  mission -> 4 routes", fig["routes_ms"], "ms"))
    print(summary("  coordinator plan time", fig["plan time"], "ms"))
    print(summary("ffrs_mission (Cyclone), process", fig["wall_cyclone"], "ms"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
