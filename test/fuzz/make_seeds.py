#!/usr/bin/env python3
"""Writes the binary seed files of the ffrs fuzz corpora (test/fuzz/<target>/).

The byte layouts follow packages/ffrs_fuzz/src/fuzz_common.hpp (ByteReader: raw values little
endian, range() from 8 bytes, fraction() from 16 bits) and each target's reading order; the CDR
seeds are XCDR1 (plain CDR, little endian) payloads with the encapsulation header, as ROS 2 and
Fast DDS write them. Text seeds (YAML, PGM) are kept as files by hand. Run from anywhere:
`python3 test/fuzz/make_seeds.py` (rewrites the binary seeds, deterministic). Names: accept_* must be
accepted by the code under test, reject_* rejected (checked by the corpus replay), seed_* either.
"""
import math
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))


class W:
    """Bytes in ByteReader order."""

    def __init__(self):
        self.b = bytearray()

    def u8(self, v):
        self.b += struct.pack("<B", v & 0xFF)
        return self

    def boolean(self, v):
        return self.u8(1 if v else 0)

    def raw(self, fmt, v):
        self.b += struct.pack("<" + fmt, v)
        return self

    def range(self, lo, v):  # ByteReader::range(lo, hi) == v
        return self.raw("Q", v - lo)

    def fraction(self, lo, hi, v):
        return self.raw("H", round((v - lo) / (hi - lo) * 65535))

    def idouble(self, lo, hi, v):  # interesting_double: "sane" branch (case >= 4)
        return self.u8(4).fraction(lo, hi, v)

    def nan(self):
        return self.u8(0)

    def inf(self, negative=False):
        return self.u8(1).u8(0 if negative else 1)

    def raw_double(self, v):
        return self.u8(2).raw("d", v)


def put(target, name, data):
    d = os.path.join(HERE, target)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as f:
        f.write(bytes(data))


def wstring(w, s, max_len):
    w.range(0, len(s))
    w.b += s.encode()


# --- occupancy_grid ----------------------------------------------------------------------------
def grid_seed(width, height, res_mode, res, origin_xy, origin_quat, exact, n, mode, cells,
              limit=None, thresh=65, null_buffer=False):
    w = W()
    w.boolean(limit is not None)
    if limit is not None:
        w.range(-1, limit)
    w.range(-2, thresh)
    wstring(w, "map", 16)
    small = width <= 40 and height <= 40
    w.u8(1 if small else 0)
    if small:
        w.range(0, width).range(0, height)
    else:
        w.raw("I", width).raw("I", height)
    if res_mode == "raw":
        w.u8(0).raw("f", res)
    else:
        w.u8(2).fraction(0.01, 5.0, res)
    # origin: x, y (sane), z = 0
    w.idouble(-1e4, 1e4, origin_xy[0]).idouble(-1e4, 1e4, origin_xy[1]).boolean(True)
    if origin_quat is None:  # identity
        w.boolean(True).boolean(True)
    else:  # raw quaternion components (raw double branch)
        w.boolean(False)
        for c in origin_quat:
            w.raw_double(c)
    w.boolean(exact)
    if not exact:
        w.range(0, n)
    w.u8(mode)
    for c in cells:
        if mode == 1:
            w.u8(0 if c == -1 else 1)
            if c != -1:
                w.boolean(c == 100)
        elif mode == 2:
            w.u8(c & 0xFF)
    if n == 0:
        w.boolean(null_buffer)
    return w.b


def occupancy_grid():
    cells = [0, 100, -1, 0, 0, 100]
    put("occupancy_grid", "accept_valid_3x2", grid_seed(3, 2, "f", 0.5, (1.0, -2.0), None, True, 6, 1, cells))
    put("occupancy_grid", "reject_length_mismatch", grid_seed(3, 2, "f", 0.5, (0, 0), None, False, 5, 2, [0] * 5))
    put("occupancy_grid", "reject_nan_resolution", grid_seed(2, 2, "raw", float("nan"), (0, 0), None, True, 4, 0, []))
    put("occupancy_grid", "reject_negative_resolution", grid_seed(2, 2, "raw", -1.0, (0, 0), None, True, 4, 0, []))
    put("occupancy_grid", "reject_huge_dims", grid_seed(0xFFFFFFFF, 0xFFFFFFFF, "f", 1.0, (0, 0), None, False, 16, 0, []))
    put("occupancy_grid", "reject_overflow_product", grid_seed(65536, 65536, "f", 1.0, (0, 0), None, False, 0, 0, []))
    put("occupancy_grid", "reject_bad_values", grid_seed(2, 2, "f", 1.0, (0, 0), None, True, 4, 2, [0, 101, -2, 50]))
    put("occupancy_grid", "reject_rotated_origin", grid_seed(2, 1, "f", 1.0, (0, 0), (0, 0, math.sin(0.4), math.cos(0.4)), True, 2, 0, []))
    put("occupancy_grid", "reject_zero_width", grid_seed(0, 5, "f", 1.0, (0, 0), None, True, 0, 0, [], null_buffer=True))
    put("occupancy_grid", "reject_over_limit", grid_seed(4, 4, "f", 1.0, (0, 0), None, True, 16, 0, [], limit=10))


# --- pose --------------------------------------------------------------------------------------
def pose_seed(stamped, x, y, yaw, eps=None, frame="map"):
    w = W()
    wstring(w, frame, 12)
    w.boolean(stamped)
    if stamped:
        w.raw("i", 1700000000).raw("I", 5)
    w.idouble(-1e3, 1e3, x).idouble(-1e3, 1e3, y).boolean(True)  # z = 0
    w.boolean(True)  # yaw form
    w.idouble(-10, 10, yaw)
    if eps is None:
        w.boolean(True).boolean(False).boolean(False).boolean(False)
    else:
        w.boolean(False).fraction(-2e-3, 2e-3, eps).boolean(True).boolean(False).boolean(True)
    if not stamped:
        for _ in range(36):
            w.idouble(-1, 1, 0.0)
    return w.b


def pose_raw_seed(stamped, comps):
    w = W()
    wstring(w, "map", 12)
    w.boolean(stamped)
    if stamped:
        w.raw("i", 0).raw("I", 0)
    w.idouble(-1e3, 1e3, 10).idouble(-1e3, 1e3, 20).boolean(True)
    w.boolean(False)
    for c in comps:
        if isinstance(c, float) and math.isnan(c):
            w.nan()
        else:
            w.raw_double(c)
    return w.b


def pose():
    put("pose", "accept_stamped_valid", pose_seed(True, 262.0, 118.0, -1.5707963))
    put("pose", "accept_covariance_valid", pose_seed(False, 20.0, 10.0, 1.5707963))
    put("pose", "reject_stamped_roll", pose_seed(True, 1.0, 2.0, 0.5, eps=1.5e-3))
    put("pose", "reject_nan_quaternion", pose_raw_seed(True, [0.0, 0.0, float("nan"), 1.0]))
    put("pose", "reject_zero_quaternion", pose_raw_seed(False, [0.0, 0.0, 0.0, 0.0]))
    put("pose", "reject_unnormalised", pose_raw_seed(True, [0.0, 0.0, 0.0, 2.0]))
    w = W()
    wstring(w, "map", 12)
    w.boolean(True).raw("i", 0).raw("I", 0).inf().idouble(-1e3, 1e3, 0).boolean(True).boolean(True)
    w.idouble(-10, 10, 0).boolean(True).boolean(False).boolean(False).boolean(False)
    put("pose", "reject_inf_position", w.b)


# --- planner -----------------------------------------------------------------------------------
def planner_seed(width, height, res_index, rects, start, goal, raw_cells=None, params=None,
                 budget=None):
    w = W()
    w.range(1, width).range(1, height).u8(res_index)
    w.fraction(-500, 500, 0.0).fraction(-500, 500, 0.0)
    if raw_cells is None:
        w.boolean(True).range(0, len(rects))
        for (x0, y0, x1, y1) in rects:
            w.range(0, x0).range(0, y0).range(x0, x1).range(y0, y1)
    else:
        w.boolean(False)
        w.b += bytes(raw_cells)
    if params is None:
        w.u8(1)
    else:
        w.u8(0).range(0, len(params))
        for sel, writer in params:
            w.u8(sel)
            writer(w)
    for p in (start, goal):
        if p is None:
            w.u8(0).nan().idouble(-1e3, 1e3, 0).idouble(-10, 10, 0)
        else:
            w.u8(1).fraction(0, 1, p[0]).fraction(0, 1, p[1]).fraction(-math.pi, math.pi, p[2])
    w.boolean(budget is not None)
    if budget is not None:
        w.idouble(0.0, 0.05, budget)
    return w.b


def planner():
    wall = [(30, 0, 33, 20)]
    put("planner", "accept_open_straight", planner_seed(64, 32, 3, [], (0.1, 0.5, 0.0), (0.9, 0.5, 0.0)))
    put("planner", "accept_wall_detour", planner_seed(64, 32, 3, wall, (0.1, 0.2, 0.0), (0.9, 0.2, 0.0)))
    put("planner", "accept_u_turn", planner_seed(48, 48, 3, [], (0.3, 0.3, 0.0), (0.3, 0.7, math.pi * 0.999)))
    put("planner", "reject_goal_blocked", planner_seed(32, 32, 2, [(20, 10, 31, 20)], (0.1, 0.5, 0.0), (0.8, 0.5, 0.0)))
    put("planner", "reject_nan_start", planner_seed(16, 16, 1, [], None, (0.5, 0.5, 0.0)))
    put("planner", "seed_raw_cells", planner_seed(16, 8, 1, [], (0.2, 0.5, 0.0), (0.8, 0.5, 0.0),
                                                  raw_cells=[0x81] * 16))
    put("planner", "reject_tiny_map", planner_seed(1, 1, 0, [], (0.5, 0.5, 0.0), (0.5, 0.5, 0.0)))
    put("planner", "reject_bad_params", planner_seed(
        32, 32, 3, [], (0.2, 0.5, 0.0), (0.8, 0.5, 0.0),
        params=[(1, lambda w: w.range(-1, 3)), (3, lambda w: w.nan())]))
    put("planner", "seed_short_budget", planner_seed(64, 64, 3, wall, (0.1, 0.1, 0.0), (0.9, 0.9, 1.0), budget=0.001))


# --- cdr (XCDR1, little endian) ----------------------------------------------------------------
class Cdr:
    def __init__(self):
        self.b = bytearray()

    def align(self, n):
        while len(self.b) % n:
            self.b.append(0)

    def put(self, fmt, v, n):
        self.align(n)
        self.b += struct.pack("<" + fmt, v)
        return self

    def u8(self, v): return self.put("B", v, 1)
    def i32(self, v): return self.put("i", v, 4)
    def u32(self, v): return self.put("I", v, 4)
    def f32(self, v): return self.put("f", v, 4)
    def f64(self, v): return self.put("d", v, 8)
    def boolean(self, v):
        self.b.append(1 if v else 0)
        return self

    def string(self, s):
        s = s.encode() + b"\0"
        self.u32(len(s))
        self.b += s
        return self

    def header(self, frame, sec=1700000000, nsec=0):
        return self.i32(sec).u32(nsec).string(frame)

    def pose(self, x, y, yaw, quat=None):
        self.f64(x).f64(y).f64(0.0)
        q = quat if quat is not None else (0.0, 0.0, math.sin(yaw / 2), math.cos(yaw / 2))
        for c in q:
            self.f64(c)
        return self

    def pose_stamped(self, frame, x, y, yaw, quat=None):
        return self.header(frame).pose(x, y, yaw, quat)


def cdr_file(selector, payload, big_endian=False):
    return bytes([selector]) + (b"\x00\x00\x00\x00" if big_endian else b"\x00\x01\x00\x00") + bytes(payload)


def cdr():
    # OccupancyGrid 3x2
    c = Cdr().header("map").i32(0).u32(0).f32(0.5).u32(3).u32(2).pose(1.0, -2.0, 0.0)
    c.u32(6)
    c.b += bytes([0, 100, 0xFF, 0, 0, 100])
    put("cdr", "accept_occupancy_grid", cdr_file(0, c.b))
    c = Cdr().header("map").i32(0).u32(0).f32(0.5).u32(3).u32(2).pose(0, 0, 0).u32(0x7FFFFFFF)
    put("cdr", "reject_occupancy_grid_lying_length", cdr_file(0, c.b))
    # PoseStamped
    put("cdr", "accept_pose_stamped", cdr_file(1, Cdr().pose_stamped("map", 262.0, 118.0, -math.pi / 2).b))
    nan = float("nan")
    put("cdr", "reject_pose_stamped_nan", cdr_file(1, Cdr().pose_stamped("map", nan, 0, 0).b))
    # big endian PoseStamped
    be = bytearray()
    def be_put(fmt, v, n):
        while len(be) % n:
            be.append(0)
        be.extend(struct.pack(">" + fmt, v))
    be_put("i", 5, 4); be_put("I", 6, 4); be_put("I", 4, 4); be.extend(b"map\0")
    for v in (1.0, 2.0, 0.0, 0.0, 0.0, 0.0, 1.0):
        be_put("d", v, 8)
    put("cdr", "accept_pose_stamped_be", cdr_file(1, be, big_endian=True))
    # PoseWithCovarianceStamped
    c = Cdr().header("map").pose(20.0, 10.0, math.pi / 2)
    for k in range(36):
        c.f64(0.25 if k % 7 == 0 else 0.0)
    put("cdr", "accept_pose_with_covariance", cdr_file(2, c.b))
    # PlanRequest
    c = Cdr().string("req-1").string("robot").boolean(True)
    c.pose_stamped("map", 20.0, 10.0, math.pi / 2).pose_stamped("map", 262.0, 118.0, -math.pi / 2)
    c.string("proposed").f64(1.0)
    put("cdr", "accept_plan_request", cdr_file(3, c.b))
    c = Cdr().string("").string("").boolean(False)
    c.pose_stamped("", 0, 0, 0).pose_stamped("odom", 1, 1, 0, quat=(0.0, 0.0, 0.0, 0.0))
    c.string("fancy").f64(nan)
    put("cdr", "reject_plan_request_bad", cdr_file(3, c.b))
    # Mission
    c = Cdr().string("m1").string("shooter").string("hose")
    c.pose_stamped("map", 262.0, 118.0, -math.pi / 2).pose_stamped("map", 10.0, 5.0, 0.0)
    c.boolean(False)
    for v in (300.0, 5.0, 12.0, 1.0, 1.0):
        c.f64(v)
    mission_head = bytearray(c.b)
    c.boolean(False)
    for v in (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0):  # no fire: position x, y, z, radius, Q, wind
        c.f64(v)
    c.string("")  # pair_id: the coordinator assigns a pair
    put("cdr", "accept_mission", cdr_file(4, c.b))
    for name, radius in (("accept_mission_fire", 8.0), ("reject_mission_fire_negative", -3.0)):
        c = Cdr()
        c.b = bytearray(mission_head)
        c.boolean(True)
        for v in (174.0, 94.0, 0.0, radius, 0.0, math.pi / 2, 3.0):
            c.f64(v)
        c.string("pair1")
        put("cdr", name, cdr_file(4, c.b))
    # HazardZones: a circle and a triangle; a polygon of 2 vertices
    for name, verts in (("accept_hazard_zones", [(0, 0), (10, 0), (0, 10)]),
                        ("reject_hazard_zones_2_vertices", [(0, 0), (10, 0)])):
        c = Cdr().header("map").u32(2)
        c.string("gas").u8(0).f64(60.0).f64(60.0).f64(0.0).f64(10.0).u32(0)
        c.string("rubble").u8(1).f64(0.0).f64(0.0).f64(0.0).f64(0.0).u32(len(verts))
        for x, y in verts:
            c.f64(float(x)).f64(float(y)).f64(0.0)
        put("cdr", name, cdr_file(5, c.b))
    put("cdr", "reject_truncated", cdr_file(4, mission_head[:20]))
    put("cdr", "reject_xcdr2_header", bytes([1, 0x00, 0x07, 0, 0]) + bytes(16))


if __name__ == "__main__":
    occupancy_grid()
    pose()
    planner()
    cdr()
