#!/usr/bin/env python3
"""DDS Security system test (loopback, own domain and topic prefixes; CYCLONEDDS_URI is set by
CTest). A fresh keystore is made with scripts/make_keystore.sh in the work folder, plus a second,
foreign one (its own CAs, same subject names). A secured planner, map publisher and coordinator
run as processes; then:
  (a) hq's goal is planned (path received);
  (b) a participant without credentials gets no status, the planner logs nothing for it;
  (c) an hq identity signed by the foreign CA: no status, nothing logged;
  (d) a robot identity (shooter) may not publish plan requests or goals: its topic/writer is
      refused (Not Allowed By Security);
  (e) a tampered permissions document (one byte of the signed text) or governance document, a
      missing keystore, a key of another identity: participant creation fails with a message
      naming the file; the secured planner exits non-zero with that message;
and after each, hq's next goal is still planned. A mission from hq is planned by the secured
coordinator, one from a robot identity or an unsecured participant is not.
Control: the unsecured goal is planned by an unsecured planner (so (b) is not vacuous).
On the wire (raw capture of loopback, when permitted): neither the request id nor the topic
name of a secured goal appears in clear, while both do for an unsecured goal.
--measure N also times N secured and N unsecured goals (discovery and request->status)."""
import argparse
import os
import re
import shutil
import signal
import socket
import statistics
import subprocess
import sys
import threading
import time

import ffrs_topic_table

FAILURES = []


def check(cond, msg):
    print(("ok: " if cond else "FAIL: ") + msg, flush=True)
    if not cond:
        FAILURES.append(msg)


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


def run(args, timeout=60, cwd=None):
    t0 = time.monotonic()
    try:
        r = subprocess.run(args, capture_output=True, text=True, timeout=timeout, cwd=cwd)
    except subprocess.TimeoutExpired:
        return None, "", "hung (killed)", time.monotonic() - t0
    return r.returncode, r.stdout, r.stderr, time.monotonic() - t0


def goal_times_ms(stdout):
    """(request written -> status received, the planner's own time) as ffrs_goal prints them."""
    m = re.search(r"time: planner ([0-9.]+) ms .*goal to status ([0-9.]+) ms", stdout)
    return (float(m.group(2)), float(m.group(1))) if m else (None, None)


def wait_log(path, text, timeout):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if os.path.exists(path) and text in open(path).read():
            return True
        time.sleep(0.1)
    return False


class LoopbackCapture:
    """Raw capture of every packet on 'lo' (AF_PACKET; needs root or CAP_NET_RAW)."""

    def __init__(self):
        self.sock = socket.socket(socket.AF_PACKET, socket.SOCK_RAW, socket.htons(0x0003))
        self.sock.bind(("lo", 0))
        self.sock.settimeout(0.2)
        self.data = []
        self.stop = False
        self.thread = threading.Thread(target=self._run, daemon=True)
        self.thread.start()

    def _run(self):
        while not self.stop:
            try:
                self.data.append(self.sock.recv(65535))
            except socket.timeout:
                pass

    def finish(self):
        self.stop = True
        self.thread.join()
        self.sock.close()
        return b"".join(self.data)

    # The authentication handshake (DDS Security's ParticipantStatelessMessage, writer entity id
    # 00 02 01 c3) carries each side's signed permissions document in clear, as the standard
    # has it; it names the topics a participant may use.
    HANDSHAKE_WRITER = bytes([0x00, 0x02, 0x01, 0xC3])

    def without_handshake(self):
        return b"".join(p for p in self.data if self.HANDSHAKE_WRITER not in p)


def tamper_one_byte(path, needle):
    """Changes one byte of the signed text inside an S/MIME document (the signature is kept)."""
    data = open(path, "rb").read()
    i = data.find(needle.encode())
    assert i >= 0, f"{needle} not in {path}"
    j = i + len(needle) - 1
    data = data[:j] + bytes([data[j] ^ 0x01]) + data[j + 1:]
    open(path, "wb").write(data)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--dds-bin", required=True)
    ap.add_argument("--fleet-bin", required=True)
    ap.add_argument("--repo", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--domain", type=int, default=50)
    ap.add_argument("--probe", required=True, help="faults_probe (its --forge mode)")
    ap.add_argument("--measure", type=int, default=0, help="timed goals per mode (0: none)")
    a = ap.parse_args()
    for k in ("dds_bin", "fleet_bin", "repo", "work", "probe"):
        setattr(a, k, os.path.abspath(getattr(a, k)))
    os.makedirs(a.work, exist_ok=True)
    dds = lambda n: os.path.join(a.dds_bin, n)
    T = ffrs_topic_table.load(a.dds_bin)
    fleet = lambda n: os.path.join(a.fleet_bin, n)
    log = lambda n: os.path.join(a.work, n)
    dom = str(a.domain)
    pid = os.getpid()
    prefix, open_prefix = f"sec{pid}/", f"open{pid}/"
    mapfile = os.path.join(a.repo, "config", "maps", "petrochem.yaml")
    check("CYCLONEDDS_URI" in os.environ and "loopback" in os.environ["CYCLONEDDS_URI"],
          "CYCLONEDDS_URI names the loopback configuration")

    # Fresh keystores: ours and a foreign one (other CAs, same subject names).
    ks, foreign = os.path.join(a.work, "keystore"), os.path.join(a.work, "foreign")
    script = os.path.join(a.repo, "scripts", "make_keystore.sh")
    for d in (ks, foreign):
        shutil.rmtree(d, ignore_errors=True)
        rc, out, err, _ = run([script, "--out", d, "--days", "2", "--prefix", prefix],
                              timeout=120)
        check(rc == 0 and os.path.exists(os.path.join(d, "hq", "permissions.p7s")),
              f"make_keystore.sh --out {os.path.basename(d)} ({err.strip()[-200:]})")
    rc, _, err, _ = run([script, "--out", ks])
    check(rc == 2 and "already holds a keystore" in err, "make_keystore.sh refuses to overwrite")
    for bad_args, what in ((["--domains", "0-231"], "within 0-230"),
                           (["--identities", "hq bad/name"], "bad identity name"),
                           (["--days", "x"], "positive integer")):
        rc, _, err, _ = run([script, "--out", os.path.join(a.work, "badks")] + bad_args)
        check(rc == 2 and what in err, f"make_keystore.sh {' '.join(bad_args)}: {err.strip()[:80]}")

    def sec(keystore, identity):
        return ["--keystore", keystore, "--identity", identity]

    def goal(extra, gid, timeout=20, pre=prefix, x="262", y="118", yaw="-90", cwd=None):
        start = [] if "--goal-pose" in extra else ["--start", "20,10,90"]
        return run([dds("ffrs_goal"), "--domain", dom, "--prefix", pre, "--id", gid, "--x", x,
                    "--y", y, "--yaw", yaw, "--timeout", str(timeout)] + start + extra,
                   timeout=timeout + 30, cwd=cwd)

    def planner_config(name, text):
        path = log(name)
        with open(path, "w") as f:
            f.write(text)
        return path

    planner_log = log("planner.log")
    coord_log = log("coordinator.log")
    procs = Procs()
    hq_goals = [0]

    def hq_still_planned(after):
        hq_goals[0] += 1
        gid = f"hq-{hq_goals[0]}"
        rc, out, err, _ = goal(sec(ks, "hq"), gid)
        check(rc == 0 and "status: ok" in out and "path:" in out and f"[{gid}]" in
              open(planner_log).read(), f"hq's goal {gid} still planned after {after}")

    try:
        cfg = planner_config("planner_secure.yaml",
                             f"dds: {{security: {{keystore: '{ks}', identity: planner}}}}\n")
        planner = procs.start([dds("ffrs_planner"), "--config", cfg, "--domain", dom, "--prefix",
                               prefix], planner_log)
        procs.start([dds("ffrs_map_pub"), mapfile, "--domain", dom, "--prefix", prefix]
                    + sec(ks, "hq"), log("map_pub.log"))
        ccfg = planner_config("coordinator_secure.yaml",
                              f"dds: {{security: {{keystore: '{ks}', identity: coordinator}}}}\n")
        coord = procs.start([fleet("ffrs_coordinator"), "--config", ccfg, "--domain", dom,
                             "--prefix", prefix], coord_log)
        check(wait_log(planner_log, "serving robot", 20), "secured planner starts")
        check(wait_log(planner_log, "map accepted", 20),
              "secured planner received hq's map (secure discovery with the map publisher)")

        # (a) hq's goal is planned and the path received.
        rc, out, err, _ = goal(sec(ks, "hq"), "hq-a", timeout=30)
        print(out, err)
        check(rc == 0 and "status: ok" in out and "path:" in out,
              "(a) hq's goal planned, path received")
        check("[hq-a]" in open(planner_log).read(), "(a) the planner logged hq's request")
        # A relative keystore path is taken relative to the working directory.
        rc, out, err, _ = goal(sec("keystore", "hq"), "hq-rel", cwd=a.work)
        check(rc == 0 and "status: ok" in out, f"relative --keystore from the cwd works ({err.strip()})")

        # (b) no credentials: never discovered, never reaches the planner.
        rc, out, err, _ = goal([], "nocred-b", timeout=5)
        check(rc == 3 and "timeout" in out, f"(b) unsecured goal gets no status (rc={rc})")
        check("nocred-b" not in open(planner_log).read(), "(b) planner logged nothing for it")
        hq_still_planned("(b)")

        # (c) identity signed by a foreign CA.
        rc, out, err, _ = goal(sec(foreign, "hq"), "foreign-c", timeout=5)
        check(rc == 3 and "timeout" in out, f"(c) foreign-CA hq gets no status (rc={rc})")
        check("foreign-c" not in open(planner_log).read(), "(c) planner logged nothing for it")
        hq_still_planned("(c)")
        # A foreign-CA peer that keeps trying for 20 s: Cyclone reports each failed handshake
        # (about one a second); the planner's log shows the first 3 of each kind of message
        # (hex digits ignored; a handshake fails as a request or as a reply, which side depends
        # on the participants' GUIDs), then one per 30 s.
        before = len(open(planner_log).read().splitlines())
        rc, out, err, _ = goal(sec(foreign, "hq"), "foreign-long", timeout=20)
        time.sleep(0.5)
        lines = [ln for ln in open(planner_log).read().splitlines()[before:] if "handshake" in ln]
        kinds = {}
        for ln in lines:
            k = re.sub(r"[0-9a-fA-F]+", "#", ln)
            kinds[k] = kinds.get(k, 0) + 1
        check(rc == 3 and all(n <= 4 for n in kinds.values()),
              f"(c) a foreign-CA peer for 20 s costs at most 4 log lines per kind of message "
              f"({len(lines)} lines, {sorted(kinds.values())} per kind)")
        # A foreign certificate in our keystore (our CAs): refused locally, naming the file.
        mixed = os.path.join(a.work, "mixed")
        shutil.rmtree(mixed, ignore_errors=True)
        shutil.copytree(ks, mixed)
        for f in ("cert.pem", "key.pem"):
            shutil.copy(os.path.join(foreign, "hq", f), os.path.join(mixed, "hq", f))
        rc, out, err, _ = goal(sec(mixed, "hq"), "mixed-c", timeout=5)
        check(rc == 1 and "not signed by the identity CA" in err and
              os.path.join(mixed, "hq", "cert.pem") in err,
              f"(c) foreign certificate with our CA refused, naming the file: {err.strip()}")

        # (d) a robot identity may read statuses but not publish plan requests or goals.
        rc, out, err, _ = goal(sec(ks, "shooter"), "shooter-d", timeout=10)
        check(rc == 1 and "Not Allowed By Security" in err and T.plan_request in err,
              f"(d) shooter's plan request writer refused: {err.strip()}")
        rc, out, err, _ = goal(sec(ks, "shooter") + ["--goal-pose"], "shooter-d2", timeout=10)
        check(rc == 1 and "Not Allowed By Security" in err and T.goal_pose in err,
              f"(d) shooter's goal_pose writer refused: {err.strip()}")
        check("shooter-d" not in open(planner_log).read(), "(d) planner logged nothing for it")
        hq_still_planned("(d)")

        # (e) tampered documents, missing files, wrong key: refused with the file named.
        bad = os.path.join(a.work, "tampered")
        shutil.rmtree(bad, ignore_errors=True)
        shutil.copytree(ks, bad)
        perm = os.path.join(bad, "hq", "permissions.p7s")
        tamper_one_byte(perm, "<max>230")  # the domain range of hq's grant
        rc, out, err, _ = goal(sec(bad, "hq"), "tampered-e", timeout=5)
        check(rc == 1 and perm in err and "signature does not verify" in err,
              f"(e) tampered permissions refused, naming the file: {err.strip()}")
        check("tampered-e" not in open(planner_log).read(), "(e) planner logged nothing for it")
        # Cyclone's own check refuses it too (ffrs's file checks switched off).
        os.environ["FFRS_DDS_SECURITY_NO_PRECHECK"] = "1"
        rc, out, err, _ = goal(sec(bad, "hq"), "tampered-e2", timeout=5)
        del os.environ["FFRS_DDS_SECURITY_NO_PRECHECK"]
        check(rc == 1 and "dds_create_participant with DDS Security" in err,
              f"(e) Cyclone itself refuses the tampered permissions: {err.strip()[-300:]}")
        gov = os.path.join(bad, "governance.p7s")
        shutil.copy(os.path.join(ks, "hq", "permissions.p7s"), perm)
        tamper_one_byte(gov, "<data_protection_kind>ENCRYPT")
        rc, out, err, _ = goal(sec(bad, "hq"), "tampered-g", timeout=5)
        check(rc == 1 and gov in err and "signature does not verify" in err,
              f"(e) tampered governance refused, naming the file: {err.strip()}")
        # The same for a component: a planner with a tampered permissions document exits
        # non-zero at start-up, naming the file.
        shutil.copy(os.path.join(ks, "governance.p7s"), gov)
        pperm = os.path.join(bad, "planner", "permissions.p7s")
        tamper_one_byte(pperm, "<max>230")
        bcfg = planner_config("planner_tampered.yaml",
                              f"dds: {{security: {{keystore: '{bad}', identity: planner}}}}\n")
        rc, out, err, _ = run([dds("ffrs_planner"), "--config", bcfg, "--domain", dom, "--prefix",
                               f"bad{pid}/"], timeout=30)
        check(rc == 1 and pperm in err, f"(e) planner with tampered permissions exits 1: {err.strip()}")
        # Missing keystore / identity, a key of another identity, a config without keystore.
        rc, out, err, _ = goal(sec(os.path.join(a.work, "nowhere"), "hq"), "missing-e", timeout=5)
        check(rc == 1 and "cannot read" in err and "identity_ca.pem" in err,
              f"missing keystore refused, naming the file: {err.strip()}")
        rc, out, err, _ = goal(sec(ks, "nobody"), "nobody-e", timeout=5)
        check(rc == 1 and os.path.join(ks, "nobody", "cert.pem") in err,
              f"unknown identity refused, naming the file: {err.strip()}")
        wrongkey = os.path.join(a.work, "wrongkey")
        shutil.rmtree(wrongkey, ignore_errors=True)
        shutil.copytree(ks, wrongkey)
        shutil.copy(os.path.join(ks, "shooter", "key.pem"), os.path.join(wrongkey, "hq", "key.pem"))
        rc, out, err, _ = goal(sec(wrongkey, "hq"), "wrongkey-e", timeout=5)
        check(rc == 1 and "does not belong to certificate" in err,
              f"key of another identity refused: {err.strip()}")
        ncfg = planner_config("planner_nokeystore.yaml", "dds: {security: {identity: planner}}\n")
        rc, out, err, _ = run([dds("ffrs_planner"), "--config", ncfg, "--domain", dom], timeout=20)
        check(rc == 2 and "'dds.security.keystore'" in err,
              f"identity without keystore is a config error: {err.strip()}")
        check(planner.poll() is None, "secured planner still running")
        hq_still_planned("(e)")

        # (f) least privilege: each role writes only its own topics. Refused writes (the
        # writer is not even created), then the same writes by the role they belong to.
        def forge(identity, topic, kind):
            return run([a.probe, "--domain", dom, "--prefix", prefix, "--forge", topic,
                        "--forge-type", kind] + sec(ks, identity), timeout=30)
        for identity, topic, kind, why in (
                ("hose", T.initialpose, "posecov", "a robot moving the planner's robot pose"),
                ("hose", T.shooter_pose, "pose", "a robot publishing another robot's pose"),
                ("planner", T.shooter_plan, "path", "the planner forging a coordinator route"),
                ("planner", T.hose_laid_hose, "path", "the planner forging the laid hose"),
                ("coordinator", T.plan, "path", "the coordinator writing the planner's plan"),
                ("shooter", T.shooter_plan, "path", "a robot writing its own route"),
                ("shooter", T.map, "path", "a robot writing the map")):
            rc, out, err, _ = forge(identity, topic, kind)
            check(rc == 4 and "refused" in out and "Not Allowed By Security" in out,
                  f"(f) {why} ({identity} -> rt/{prefix}{topic}) refused: {out.strip()[-160:]}")
        for identity, topic, kind in (("hose", T.hose_pose, "pose"), ("hq", T.initialpose, "posecov"),
                                      ("coordinator", T.shooter_plan, "path")):
            rc, out, err, _ = forge(identity, topic, kind)
            check(rc == 0 and "written" in out,
                  f"(f) {identity} may write rt/{prefix}{topic} ({out.strip()[-160:]} {err.strip()[-160:]})")

        # Coordinator: hq's mission planned; a robot's or an unsecured one's never reaches it.
        mission = [fleet("ffrs_mission"), "--domain", dom, "--prefix", prefix, "--target",
                   "120,15,0", "--source", "10,5"]
        rc, out, err, _ = run(mission + sec(ks, "hq") + ["--id", "m-hq", "--shooter-pose",
                                                          "12,14,0", "--hose-pose", "4,14,0",
                                                          "--timeout", "60"], timeout=90)
        print(out, err)
        check(rc == 0 and "state: planned" in out, "hq's mission planned by the secured coordinator")
        rc, out, err, _ = run(mission + sec(ks, "hose") + ["--id", "m-hose", "--timeout", "10"])
        check(rc == 1 and "Not Allowed By Security" in err and T.mission in err,
              f"hose robot's mission writer refused: {err.strip()}")
        rc, out, err, _ = run(mission + ["--id", "m-open", "--timeout", "5"])
        check(rc == 3 and "timeout" in out, f"unsecured mission gets no status (rc={rc})")
        clog = open(coord_log).read()
        check("m-hq" in clog and "m-hose" not in clog and "m-open" not in clog,
              "coordinator logged hq's mission only")
        check(coord.poll() is None, "secured coordinator still running")

        # Control: the same unsecured goal is planned by an unsecured planner.
        procs.start([dds("ffrs_planner"), "--domain", dom, "--prefix", open_prefix],
                    log("planner_open.log"))
        procs.start([dds("ffrs_map_pub"), mapfile, "--domain", dom, "--prefix", open_prefix],
                    log("map_pub_open.log"))
        wait_log(log("planner_open.log"), "map accepted", 20)
        rc, out, err, _ = goal([], "open-1", timeout=30, pre=open_prefix)
        if rc != 0:
            print(out, err)

        # On the wire: a secured request's id and topic name never appear in clear.
        try:
            cap = LoopbackCapture()
        except (PermissionError, OSError) as e:
            cap = None
            print(f"note: no raw capture on lo ({e}); wire checks not run", flush=True)
        if cap:
            marker = f"WIREMARK{pid}"
            rc1, out1, _, _ = goal(sec(ks, "hq"), marker + "-secure", timeout=30)
            rc2, out2, _, _ = goal([], marker + "-plain", timeout=30, pre=open_prefix)
            wire = cap.finish()
            check(rc1 == 0 and rc2 == 0, "wire check: both goals planned")
            check((marker + "-plain").encode() in wire and f"{open_prefix}ffrs/plan_request"
                  .encode() in wire, "wire check: the capture sees the unsecured id and topic")
            check((marker + "-secure").encode() not in wire,
                  "wire check: the secured request id is never in clear (data encrypted)")
            check(f"{prefix}ffrs/plan_request".encode() not in cap.without_handshake(),
                  "wire check: the secured topic name is never in clear outside the "
                  "authentication handshake, whose signed permissions name it (discovery "
                  "encrypted)")
        check(rc == 0 and "status: ok" in out, "control: unsecured goal planned by unsecured planner")

        if a.measure > 0:
            res = {}
            for mode, extra, pre in (("secure", sec(ks, "hq"), prefix), ("plain", [], open_prefix)):
                walls, lat, over = [], [], []
                for i in range(a.measure):
                    rc, out, err, wall = goal(extra, f"m-{mode}-{i}", timeout=30, pre=pre,
                                              x="150", y="40", yaw="0")
                    total, core = goal_times_ms(out)
                    if rc == 0 and total is not None:
                        walls.append(wall * 1000)
                        lat.append(total)
                        over.append(total - core)
                res[mode] = (walls, lat)
                q = lambda v, f: sorted(v)[min(len(v) - 1, int(f * len(v)))]
                print(f"measure {mode}: {len(walls)}/{a.measure} ok; ffrs_goal process (start, "
                      f"discovery, request, status, path) p50 {q(walls, .5):.0f} ms, max "
                      f"{max(walls):.0f} ms; request->status p50 {q(lat, .5):.2f} ms, max "
                      f"{max(lat):.2f} ms; minus planner time p50 {q(over, .5):.2f} ms, max "
                      f"{max(over):.2f} ms", flush=True)
            check(all(len(res[m][0]) == a.measure for m in res), "every measured goal planned")

        planner.send_signal(signal.SIGINT)
        try:
            rc = planner.wait(10)
        except subprocess.TimeoutExpired:
            rc = None
        check(rc == 0, f"secured planner exits cleanly on SIGINT (rc={rc})")
    finally:
        procs.stop_all()

    if FAILURES:
        print(f"{len(FAILURES)} failures")
        return 1
    print("all security tests passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
