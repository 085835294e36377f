#!/usr/bin/env python3
"""ffrs_bridge with DDS Security (loopback; CTest sets CYCLONEDDS_URI). A fresh keystore made with
scripts/make_keystore.sh (identities hq, planner, bridge); a secured planner and a map publisher
(hq) on a 120 m x 60 m yard. Then:
  refuse     the bridge as `bridge` (a viewer: its permissions grant only markers and
             tf_static) with --allow-publish, and again with `allow-publish = true` in a
             --config file: each exits 1 at start with an error naming the identity, the
             refused topic and Not Allowed By Security, before it listens;
  view       the bridge as `bridge` without publishing: Foxglove's client receives hq's map,
             the plan of hq's goal, the markers drawing that plan and the static map frame,
             all over secured DDS; it offers no clientPublish;
  command    the bridge as `hq` (allowed to command) with --allow-publish: a goal published
             by the client is planned by the secured planner; without --water-source a fire
             on /clicked_point is refused with a status naming it;
  robot      the bridge as a robot identity (shooter) offers the channels its permissions let
             it read (10 of 18), warns naming each one refused, and publishes no markers;
  unsecured  a bridge without credentials on the secured domain receives no map.
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import test_bridge as tb  # noqa: E402  (client runs, checks)
import test_faults as tf  # noqa: E402  (maps, processes)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--dds-bin", required=True)
    ap.add_argument("--bridge", required=True)
    ap.add_argument("--client", required=True)
    ap.add_argument("--repo", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--domain", type=int, required=True)
    ap.add_argument("--port", type=int, required=True)
    a = ap.parse_args()
    os.makedirs(a.work, exist_ok=True)
    check = tf.check
    check("CYCLONEDDS_URI" in os.environ, "CYCLONEDDS_URI is set (loopback only)")
    a.dom, prefix = str(a.domain), f"bsec{os.getpid()}/"
    ks = os.path.join(a.work, "keystore")
    shutil.rmtree(ks, ignore_errors=True)
    r = subprocess.run([os.path.join(a.repo, "scripts", "make_keystore.sh"), "--out", ks,
                        "--days", "2", "--prefix", prefix, "--identities", "hq planner bridge shooter"],
                       capture_output=True, text=True, timeout=120)
    check(r.returncode == 0 and os.path.exists(os.path.join(ks, "bridge", "permissions.p7s")),
          f"make_keystore.sh with the bridge identity ({r.stderr.strip()[-200:]})")
    perms = open(os.path.join(ks, "bridge", "permissions.xml")).read()
    granted = perms.split("<publish>")[1].split("</publish>")[0]
    check(f"rt/{prefix}markers" in granted and f"rt/{prefix}tf_static" in granted and
          "goal_pose" not in granted and "ffrs/mission" not in granted,
          "the bridge identity may publish markers and tf_static only")
    if tf.FAILURES:
        return 1
    sec = lambda ident: ["--keystore", ks, "--identity", ident]
    common = ["--domain", a.dom, "--prefix", prefix]
    procs = tf.Procs(a.work)
    mapfile = os.path.join(a.work, "yard.yaml")
    w, h = 120, 60
    m = {"w": w, "h": h, "px": bytearray([254] * (w * h)), "res": 1.0, "origin": [0.0, 0.0],
         "occ": 0.65, "free": 0.196, "negate": 0}
    tf.block_rect(m, 50.0, 0.0, 60.0, 25.0)
    tf.write_map(m, mapfile)
    cfg = os.path.join(a.work, "planner_secure.yaml")
    open(cfg, "w").write(f"dds: {{security: {{keystore: '{ks}', identity: planner}}}}\n")
    try:
        procs.start([os.path.join(a.dds_bin, "ffrs_planner"), "--config", cfg] + common,
                    "planner.log")
        procs.start([os.path.join(a.dds_bin, "ffrs_map_pub"), mapfile] + common + sec("hq"),
                    "map_pub.log")
        check(tf.wait_log(os.path.join(a.work, "planner.log"), "map accepted", 30),
              "the secured planner has hq's map")

        # refuse: a viewer identity cannot enable publishing (option and configuration key).
        conf = os.path.join(a.work, "bridge_publish.toml")
        open(conf, "w").write("# the bridge's configuration key\nallow-publish = true\n")
        for how, extra in (("--allow-publish", ["--allow-publish"]),
                           ("allow-publish = true in --config", ["--config", conf])):
            t0 = time.monotonic()
            r = subprocess.run([a.bridge, "--port", str(a.port)] + common + sec("bridge") + extra,
                               capture_output=True, text=True, timeout=60)
            err = r.stderr
            print(f"--- bridge as 'bridge', {how} (rc {r.returncode}, "
                  f"{time.monotonic() - t0:.1f} s)\n{r.stdout}{err}", flush=True)
            check(r.returncode == 1 and "identity 'bridge' is not permitted to command" in err and
                  f"rt/{prefix}goal_pose" in err and "Not Allowed By Security" in err and
                  "listening" not in r.stdout,
                  f"the bridge identity with {how}: refused at start with a clear error")

        # view: the bridge identity without publishing forwards secured DDS to Foxglove.
        view = procs.start([a.bridge, "--port", str(a.port)] + common + sec("bridge"),
                           "bridge_view.log")
        check(tf.wait_log(os.path.join(a.work, "bridge_view.log"), "listening on ws://", 30),
              "the bridge as 'bridge' (publishing off) listens")
        p, out, log = tb.run_client(a, "observe", a.port, prefix, "sec_observe", background=True)
        check(tf.wait_log(log, "subscribed to", 30), "the observing client subscribed")
        r = subprocess.run(tf.goal_cmd(a, a.dom, prefix, tb.START, tb.GOAL,
                                       ["--id", "bsec-goal", "--timeout", "40"] + sec("hq")),
                           capture_output=True, text=True, timeout=60)
        print(f"--- ffrs_goal as hq (rc {r.returncode})\n{r.stdout}{r.stderr}", flush=True)
        check(r.returncode == 0, "hq's goal planned by the secured planner")
        rc = p.wait(90)
        print(f"--- client sec_observe (rc {rc})\n{open(log).read()}", flush=True)
        check(rc == 0, "through the secured bridge: map, plan, markers of the plan, map frame")
        d = json.load(open(out)) if os.path.exists(out) else {}
        info = d.get("serverInfo") or {}
        check("clientPublish" not in info.get("capabilities", ["?"]),
              "the viewer bridge offers no clientPublish")
        if d.get("map"):
            tb.check_map(m, d["map"])

        # command: hq may enable publishing; its goal is planned.
        cmd = procs.start([a.bridge, "--port", str(a.port + 1), "--allow-publish", "--no-markers"]
                          + common + sec("hq"), "bridge_hq.log")
        check(tf.wait_log(os.path.join(a.work, "bridge_hq.log"), "client publishing allowed", 30),
              "the bridge as 'hq' with --allow-publish listens, publishing allowed")
        tb.run_client(a, "publish", a.port + 1, prefix, "sec_publish",
                      ["--start", "%g,%g,%g" % tb.PUB_START, "--goal", "%g,%g,%g" % tb.PUB_GOAL])
        tb.run_client(a, "nofire", a.port + 1, prefix, "sec_nofire")

        # robot: a robot identity reads only part of the topics.
        procs.start([a.bridge, "--port", str(a.port + 2)] + common + sec("shooter"),
                    "bridge_robot.log")
        robot_log = os.path.join(a.work, "bridge_robot.log")
        check(tf.wait_log(robot_log, "listening on ws://", 30), "the bridge as 'shooter' listens")
        text = open(robot_log).read()
        refused = [t for t in tb.EXPECTED_TOPICS if f"channel /{prefix}{t} not offered" in text]
        expect = ["goal_pose", "initialpose", "ffrs/plan_request", "ffrs/hazard_zones",
                  "ffrs/mission", "hose/pose", "markers", "tf_static"]
        check(sorted(refused) == sorted(expect) and "Not Allowed By Security" in text and
              "10 channels" in text and "no markers and no map frame" in text,
              f"the robot identity's bridge offers the 10 channels it may read (refused: {refused})")
        procs.procs[-1].send_signal(2)
        procs.procs[-1].wait(10)

        # unsecured: a bridge without credentials sees nothing of the secured domain.
        procs.start([a.bridge, "--port", str(a.port + 2), "--no-markers"] + common,
                    "bridge_open.log")
        check(tf.wait_log(os.path.join(a.work, "bridge_open.log"), "listening on ws://", 30),
              "an unsecured bridge listens")
        p, out, log = tb.run_client(a, "observe", a.port + 2, prefix, "open_observe",
                                    ["--timeout", "8"], background=True)
        rc = p.wait(60)
        d = json.load(open(out)) if os.path.exists(out) else {}
        check(rc != 0 and d.get("map") is None and not d.get("counts"),
              f"the unsecured bridge received nothing from the secured domain ({d.get('counts')})")
        check(view.poll() is None and cmd.poll() is None, "the secured bridges still run")
    finally:
        procs.stop_all()
    print(f"{len(tf.FAILURES)} failed" if tf.FAILURES else "all bridge security checks passed",
          flush=True)
    return 1 if tf.FAILURES else 0


if __name__ == "__main__":
    sys.exit(main())
