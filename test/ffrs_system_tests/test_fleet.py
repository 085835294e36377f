#!/usr/bin/env python3
"""Fleet coordination end to end over loopback DDS: the real ffrs_coordinator with three pairs
(scenarios/fleet3.yaml) and a state file, driven by ffrs_scenario playing
scenarios/block_and_fire.yaml (two fires at once, a road blocked across an active route, a
third fire later). ffrs_scenario checks every plan set independently (footprints on the map of
the time, curvature, spacing, reverse motion, other pairs' laid hoses) and exits 0 only when
all pass and the expectations of the scenario hold. Then the coordinator is killed (SIGKILL)
and started again on its state file: every pair's mission, revision and routes come back; the
same missions sent again are answered from the published plans, bit for bit the routes the
scenario received last, and nothing is planned again; a road blocked after the restart replans
the mission it blocks (next revision) and no other. The scenario also moves a shooter off its
route: its mission is replanned from where the shooter is."""
import argparse
import csv
import os
import re
import signal
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from test_faults import FAILURES, block_rect, check, read_map, write_map  # noqa: E402


def load_csv(path):
    with open(path) as f:
        return [(r["x"], r["y"], r["yaw"]) for r in csv.DictReader(f)]


def wait_log(path, pattern, seconds):
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        if re.search(pattern, open(path).read()):
            return True
        time.sleep(0.05)
    return False


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--fleet-bin", required=True)
    ap.add_argument("--dds-bin", required=True)
    ap.add_argument("--repo", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--domain", required=True)
    ap.add_argument("--pose-with-covariance", action="store_true",
                    help="robots publish PoseWithCovarianceStamped (fleet.pose_type)")
    a = ap.parse_args()
    os.makedirs(a.work, exist_ok=True)
    here = os.path.dirname(os.path.abspath(__file__))
    dom, prefix = a.domain, f"fleet{os.getpid()}/"
    state = os.path.join(a.work, "state")
    for f in (state, state + ".missions"):
        if os.path.exists(f):
            os.remove(f)
    cfg = os.path.join(a.work, "coordinator.yaml")
    with open(cfg, "w") as f:
        text = open(os.path.join(here, "scenarios", "fleet3.yaml")).read()
        if a.pose_with_covariance:
            text = text.replace("\nfleet:\n", "\nfleet:\n  pose_type: PoseWithCovarianceStamped\n", 1)
            check("pose_type: PoseWithCovarianceStamped" in text, "the configuration sets pose_type")
        f.write(text)
        f.write(f"state_file: {state}\n")
    coord = [os.path.join(a.fleet_bin, "ffrs_coordinator"), "--config", cfg, "--domain", dom,
             "--prefix", prefix]
    log1 = os.path.join(a.work, "coordinator_1.log")
    procs = []
    try:
        c1 = subprocess.Popen(coord, stdout=open(log1, "w"), stderr=subprocess.STDOUT)
        procs.append(c1)
        out = os.path.join(a.work, "scenario")
        r = subprocess.run([os.path.join(a.fleet_bin, "ffrs_scenario"),
                            os.path.join(here, "scenarios", "block_and_fire.yaml"),
                            "--domain", dom, "--prefix", prefix, "--out", out]
                           + (["--pose-with-covariance"] if a.pose_with_covariance else []),
                           capture_output=True, text=True, timeout=240)
        print(r.stdout[-6000:])
        print(r.stderr[-2000:], file=sys.stderr)
        check(r.returncode == 0 and "checks: passed" in r.stdout,
              "the scenario ran and every plan set passed the independent checks")
        finals = re.findall(r"final plan of pair (\S+): mission (\S+), revision (\d+)", r.stdout)
        check(len(finals) == 3, f"three pairs with a final plan ({finals})")
        check(len(set(m for _, m, _ in finals)) == 3, "three different fires, one per pair")
        check(any(int(rev) >= 2 for _, _, rev in finals), "a replanned revision among them")
        check(re.search(r"unaffected pairs republished after a block: 0;", r.stdout) is not None,
              "no unaffected pair got a new plan after the block")
        check(re.search(r"\[tankfarm\] planned: replanned, revision 2: map update", open(log1).read())
              is not None, "the coordinator logged the replan of the blocked mission")
        check(re.search(r"\[west\] planned: replanned, revision 2: robot shooter1 left its route",
                        open(log1).read()) is not None,
              "the coordinator replanned the mission whose shooter left its route")
        check(re.search(r"\[nopair\] rejected: invalid request: unknown pair 'pair9' \(the pairs: "
                        r"pair1, pair2, pair3\)", open(log1).read()) is not None,
              "a mission for an unknown pair is rejected naming the pairs")
        check(re.search(r"\[fourth\] rejected: no free pair: every pair has an active mission",
                        open(log1).read()) is not None,
              "a fire while every pair is busy is rejected: no free pair")
        svgs = [f for f in os.listdir(out) if f.endswith(".svg")]
        check(len(svgs) >= 5, f"a picture per plan revision ({len(svgs)} SVG files)")
        # Restart on the state file.
        c1.send_signal(signal.SIGKILL)
        c1.wait(10)
        log2 = os.path.join(a.work, "coordinator_2.log")
        c2 = subprocess.Popen(coord, stdout=open(log2, "w"), stderr=subprocess.STDOUT)
        procs.append(c2)
        mp = subprocess.Popen([os.path.join(a.dds_bin, "ffrs_map_pub"),
                               os.path.join(a.repo, "config", "maps", "petrochem.yaml"),
                               "--domain", dom, "--prefix", prefix],
                              stdout=open(os.path.join(a.work, "map_pub.log"), "w"),
                              stderr=subprocess.STDOUT)
        procs.append(mp)
        check(wait_log(log2, r"restored from the state file", 20),
              "the restarted coordinator restores its plans")
        for pair, mission, rev in finals:
            n = pair[-1]
            mout = os.path.join(a.work, f"after_{pair}")
            m = subprocess.run([os.path.join(a.fleet_bin, "ffrs_mission"), "--domain", dom,
                                "--prefix", prefix, "--timeout", "30", "--id", mission,
                                "--pair", pair, "--shooter-id", f"shooter{n}",
                                "--hose-id", f"hose{n}", "--target", "100,100,0",
                                "--source", "35,10", "--out", mout],
                               capture_output=True, text=True, timeout=60)
            print(m.stdout[-1500:])
            check(m.returncode == 0 and "already planned" in m.stdout,
                  f"{mission} sent again after the restart: answered from the published plan")
            check(f"pair: {pair}, revision {rev}" in m.stdout,
                  f"{mission}: pair {pair} and revision {rev} came back")
            same = all(load_csv(os.path.join(mout, f"{k}.csv")) ==
                       load_csv(os.path.join(out, "final", pair, f"{k}.csv"))
                       for k in ("shooter", "hose", "rollback", "laid_hose"))
            check(same, f"{mission}: the routes after the restart are the ones of revision {rev}")
        text2 = open(log2).read()
        check(not re.search(r"\] planning", text2), "nothing planned again after the restart")
        check(len(re.findall(r"planned: restored from the state file", text2)) == 3,
              "all three missions restored")
        # After the restart the world changes again: a block on the middle of the tank farm
        # mission's shooter route (a map update from a new map publisher). That mission gets
        # the next revision from its restored request, the others stay as they are.
        tank = [(p, rv) for p, mi, rv in finals if mi == "tankfarm"]
        if check(len(tank) == 1, "the tank farm mission has a pair"):
            pair, rev = tank[0]
            route = [(float(x), float(y)) for x, y, _ in
                     load_csv(os.path.join(out, "final", pair, "shooter.csv"))]
            bx, by = route[len(route) // 2]
            m = read_map(os.path.join(a.repo, "config", "maps", "petrochem.yaml"))
            block_rect(m, bx - 2, by - 2, bx + 2, by + 2)
            blocked_yaml = os.path.join(a.work, "blocked.yaml")
            write_map(m, blocked_yaml)
            mp.send_signal(signal.SIGINT)
            mp.wait(10)
            mp2 = subprocess.Popen([os.path.join(a.dds_bin, "ffrs_map_pub"), blocked_yaml,
                                    "--domain", dom, "--prefix", prefix],
                                   stdout=open(os.path.join(a.work, "map_pub_2.log"), "w"),
                                   stderr=subprocess.STDOUT)
            procs.append(mp2)
            nxt = int(rev) + 1
            check(wait_log(log2, rf"\[tankfarm\] planned: replanned, revision {nxt}: map update", 30),
                  f"after the restart a block on its route replans tankfarm to revision {nxt}")
            time.sleep(1.0)
            text2 = open(log2).read()
            others = [mi for _, mi, _ in finals if mi != "tankfarm"]
            check(not any(re.search(rf"\[{mi}\] planned: replanned", text2) for mi in others),
                  f"the other missions ({', '.join(others)}) are not replanned")
    finally:
        for p in procs:
            if p.poll() is None:
                p.send_signal(signal.SIGINT)
        for p in procs:
            try:
                p.wait(5)
            except subprocess.TimeoutExpired:
                p.kill()
    print("all fleet tests passed" if not FAILURES else f"{len(FAILURES)} FAILED: {FAILURES}")
    return 1 if FAILURES else 0


if __name__ == "__main__":
    sys.exit(main())
