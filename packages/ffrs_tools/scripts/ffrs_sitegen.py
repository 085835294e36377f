#!/usr/bin/env python3
"""ffrs_sitegen: random benchmark sites of the kinds in ../shared/bench, for checking that the
planner's figures hold on sites it was not tuned on.

Writes a problem folder in the bench README format (field.pgm, field.yaml, problem.yaml,
queries.csv). Kinds:
  petrochem  300 m x 150 m plant: tank farms (discs), process blocks, pipe racks (long thin
             walls), a building with an unknown interior, a little debris; 15-25 m roads;
  congested  the same elements packed into 2 x 5 zones between 11-13 m roads, with clutter
             (0.6-2 m blobs) next to the buildings and on the roads;
  open       a yard with 25-40 scattered rotated boxes and discs.
Queries: start and goal poses (uniform position, uniform heading) whose footprint grown by
0.5 m is free (the public sets' poses all keep about that much), a 2 m disc can travel between
them, and they are at least 10 m apart. Standard library only.

  ffrs_sitegen.py --kind petrochem --seed 11 --queries 1000 --out DIR [--resolution 1]
"""
import argparse
import math
import os
import random
import sys
from collections import deque

FREE, OCC, UNKNOWN = 254, 0, 205


class Site:
    def __init__(self, width_m, height_m, res):
        self.res = res
        self.w = int(round(width_m / res))
        self.h = int(round(height_m / res))
        self.cells = bytearray([FREE]) * (self.w * self.h)  # row-major, j = 0 at the bottom

    def _span(self, lo, hi, n):
        return max(0, int(math.floor(lo / self.res))), min(n - 1, int(math.ceil(hi / self.res)) - 1)

    def fill(self, pred, x0, y0, x1, y1, value=OCC):
        """Sets every cell whose centre satisfies pred(x, y) inside the box [x0,x1] x [y0,y1]."""
        i0, i1 = self._span(x0, x1, self.w)
        j0, j1 = self._span(y0, y1, self.h)
        for j in range(j0, j1 + 1):
            y = (j + 0.5) * self.res
            row = j * self.w
            for i in range(i0, i1 + 1):
                if pred((i + 0.5) * self.res, y):
                    self.cells[row + i] = value

    def box(self, cx, cy, lx, ly, yaw=0.0, value=OCC):
        c, s = math.cos(yaw), math.sin(yaw)
        r = 0.5 * math.hypot(lx, ly)

        def inside(x, y):
            u, v = c * (x - cx) + s * (y - cy), -s * (x - cx) + c * (y - cy)
            return abs(u) <= 0.5 * lx and abs(v) <= 0.5 * ly

        self.fill(inside, cx - r, cy - r, cx + r, cy + r, value)

    def disc(self, cx, cy, radius, value=OCC):
        self.fill(lambda x, y: (x - cx) ** 2 + (y - cy) ** 2 <= radius * radius,
                  cx - radius, cy - radius, cx + radius, cy + radius, value)

    def border(self, t=1.0):
        W, H = self.w * self.res, self.h * self.res
        for (x0, y0, x1, y1) in ((0, 0, W, t), (0, H - t, W, H), (0, 0, t, H), (W - t, 0, W, H)):
            self.fill(lambda x, y: True, x0, y0, x1, y1)

    def free(self, x, y):
        i, j = int(math.floor(x / self.res)), int(math.floor(y / self.res))
        return 0 <= i < self.w and 0 <= j < self.h and self.cells[j * self.w + i] == FREE

    def write(self, out):
        with open(os.path.join(out, "field.pgm"), "wb") as f:
            f.write(b"P5\n%d %d\n255\n" % (self.w, self.h))
            for j in range(self.h - 1, -1, -1):  # row 0 is the top
                f.write(bytes(self.cells[j * self.w:(j + 1) * self.w]))
        with open(os.path.join(out, "field.yaml"), "w") as f:
            f.write("image: field.pgm\nresolution: %g\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
                    "occupied_thresh: 0.65\nfree_thresh: 0.196\nmode: trinary\n" % self.res)


# --- site elements (sizes [m]) ---------------------------------------------------------------

def tank_farm(site, rng, x0, y0, x1, y1):
    rows, cols = rng.choice([(1, 2), (2, 2), (2, 3), (3, 2)])
    dx, dy = (x1 - x0) / cols, (y1 - y0) / rows
    radius = min(rng.uniform(5.0, 11.0), 0.5 * min(dx, dy) - 4.0)
    for r in range(rows):
        for c in range(cols):
            if radius > 2.0:
                site.disc(x0 + (c + 0.5) * dx, y0 + (r + 0.5) * dy, radius)


def process_blocks(site, rng, x0, y0, x1, y1):
    for _ in range(rng.randint(2, 5)):
        lx, ly = rng.uniform(6.0, 22.0), rng.uniform(6.0, 16.0)
        if lx > x1 - x0 or ly > y1 - y0:
            continue
        site.box(rng.uniform(x0 + lx / 2, x1 - lx / 2), rng.uniform(y0 + ly / 2, y1 - ly / 2),
                 lx, ly)


def building_grid(site, rng, x0, y0, x1, y1, unknown_share=0.3):
    rows, cols = rng.choice([(2, 2), (2, 3)])
    dx, dy = (x1 - x0) / cols, (y1 - y0) / rows
    for r in range(rows):
        for c in range(cols):
            lx, ly = dx - rng.uniform(8.0, 12.0), dy - rng.uniform(8.0, 12.0)
            if lx < 4 or ly < 4:
                continue
            cx, cy = x0 + (c + 0.5) * dx, y0 + (r + 0.5) * dy
            site.box(cx, cy, lx, ly)
            if rng.random() < unknown_share and lx > 6 and ly > 6:
                site.box(cx, cy, lx - 4, ly - 4, value=UNKNOWN)


def pipe_rack(site, rng, x0, x1, y):
    site.box(0.5 * (x0 + x1), y, x1 - x0, rng.uniform(1.5, 3.0))


def debris(site, rng, n, x0, y0, x1, y1, lo=0.8, hi=2.5):
    for _ in range(n):
        site.box(rng.uniform(x0, x1), rng.uniform(y0, y1), rng.uniform(lo, hi),
                 rng.uniform(lo, hi), rng.uniform(0, math.pi))


def attached_debris(site, rng, n, lo=0.6, hi=2.0, reach=3.0):
    """Blobs next to the obstacles already placed (within `reach` of one): the tight spots."""
    W, H = site.w * site.res, site.h * site.res
    placed = 0
    while placed < n:
        x, y = rng.uniform(3, W - 3), rng.uniform(3, H - 3)
        if not site.free(x, y):
            continue
        a = rng.uniform(0, 2 * math.pi)
        if any(not site.free(x + d * math.cos(a + t), y + d * math.sin(a + t))
               for d in (1.0, 2.0, reach) for t in (0.0, 1.57, 3.14, 4.71)):
            site.box(x, y, rng.uniform(lo, hi), rng.uniform(lo, hi), rng.uniform(0, math.pi))
            placed += 1


def zone(site, rng, x0, y0, x1, y1):
    rng.choice([tank_farm, process_blocks, building_grid])(site, rng, x0, y0, x1, y1)


def petrochem(site, rng):
    W, H = site.w * site.res, site.h * site.res
    site.border()
    # Two bands of three zones; 15-25 m roads around them.
    cuts_x = [0.0, W / 3 + rng.uniform(-10, 10), 2 * W / 3 + rng.uniform(-10, 10), W]
    cut_y = H / 2 + rng.uniform(-10, 10)
    for band, (y0, y1) in enumerate(((0.0, cut_y), (cut_y, H))):
        for k in range(3):
            if rng.random() < 0.15:
                continue  # an empty lot
            road = rng.uniform(15.0, 25.0)
            zx0, zx1 = cuts_x[k] + road / 2, cuts_x[k + 1] - road / 2
            zy0, zy1 = y0 + road / 2, y1 - road / 2
            zone(site, rng, zx0, zy0, zx1, zy1)
            if rng.random() < 0.4:
                pipe_rack(site, rng, zx0, zx1, zy1 + rng.uniform(2.0, 4.0) if band == 0 else
                          zy0 - rng.uniform(2.0, 4.0))
    debris(site, rng, rng.randint(3, 8), 5, 5, W - 5, H - 5)


def congested(site, rng):
    W, H = site.w * site.res, site.h * site.res
    site.border()
    cols = 5
    for band in range(2):
        for k in range(cols):
            road = rng.uniform(11.0, 13.0)
            zx0, zx1 = k * W / cols + road / 2, (k + 1) * W / cols - road / 2
            y0, y1 = (0.0, H / 2) if band == 0 else (H / 2, H)
            zy0, zy1 = y0 + road / 2, y1 - road / 2
            if band == 0:
                pipe_rack(site, rng, zx0 - 2, zx1 + 2, zy1 + 1.5)
                zy1 -= 3.0
            zone(site, rng, zx0, zy0, zx1, zy1)
    # Clutter: small blobs next to the buildings and anywhere on the roads.
    attached_debris(site, rng, rng.randint(60, 90))
    debris(site, rng, rng.randint(60, 90), 3, 3, W - 3, H - 3, 0.6, 2.0)


def open_yard(site, rng):
    W, H = site.w * site.res, site.h * site.res
    site.border()
    for _ in range(rng.randint(25, 40)):
        x, y = rng.uniform(8, W - 8), rng.uniform(8, H - 8)
        if rng.random() < 0.35:
            site.disc(x, y, rng.uniform(1.5, 6.0))
        else:
            site.box(x, y, rng.uniform(2.0, 14.0), rng.uniform(1.5, 9.0), rng.uniform(0, math.pi))


# --- queries -----------------------------------------------------------------------------------

def footprint_free(site, x, y, yaw, clearance=0.5, length=3.0, width=2.0, overhang=0.5, step=0.1):
    """The footprint grown by `clearance` [m] on every side is free (sampled every `step`)."""
    length, width, overhang = length + 2 * clearance, width + 2 * clearance, overhang + clearance
    c, s = math.cos(yaw), math.sin(yaw)
    nu, nv = int(length / step) + 1, int(width / step) + 1
    for a in range(nu + 1):
        u = -overhang + length * a / nu
        for b in range(nv + 1):
            v = -0.5 * width + width * b / nv
            if not site.free(x + c * u - s * v, y + s * u + c * v):
                return False
    return True


def disc_components(site, radius=1.0):
    """Component label per cell of the cells where a disc of `radius` around the centre is free."""
    r = int(math.ceil(radius / site.res))
    offs = [(di, dj) for di in range(-r, r + 1) for dj in range(-r, r + 1)
            if (abs(di) - 0.5) ** 2 + (abs(dj) - 0.5) ** 2 <= (radius / site.res) ** 2 or
            (di == 0 and dj == 0)]
    w, h = site.w, site.h
    cells = site.cells
    ok = bytearray(w * h)
    for j in range(r, h - r):
        for i in range(r, w - r):
            ok[j * w + i] = cells[j * w + i] == FREE
    # Clear the disc around every blocked cell that borders a free one (inner blocked cells are
    # covered by their border's discs).
    for j in range(h):
        for i in range(w):
            k = j * w + i
            if cells[k] == FREE:
                continue
            if not any(0 <= ni < w and 0 <= nj < h and cells[nj * w + ni] == FREE
                       for ni, nj in ((i + 1, j), (i - 1, j), (i, j + 1), (i, j - 1))):
                continue
            for di, dj in offs:
                ni, nj = i + di, j + dj
                if 0 <= ni < w and 0 <= nj < h:
                    ok[nj * w + ni] = 0
    label = [0] * (w * h)
    n = 0
    for start in range(w * h):
        if not ok[start] or label[start]:
            continue
        n += 1
        label[start] = n
        q = deque([start])
        while q:
            c = q.popleft()
            i, j = c % w, c // w
            for ni, nj in ((i + 1, j), (i - 1, j), (i, j + 1), (i, j - 1)):
                if 0 <= ni < w and 0 <= nj < h:
                    k = nj * w + ni
                    if ok[k] and not label[k]:
                        label[k] = n
                        q.append(k)
    return label


def queries(site, rng, count, min_dist=10.0):
    label = disc_components(site)
    W, H = site.w * site.res, site.h * site.res
    out = []

    def pose():
        while True:
            x, y, yaw = rng.uniform(0, W), rng.uniform(0, H), rng.uniform(-math.pi, math.pi)
            i, j = int(x / site.res), int(y / site.res)
            if label[j * site.w + i] and footprint_free(site, x, y, yaw):
                return x, y, yaw, label[j * site.w + i]

    while len(out) < count:
        s, g = pose(), pose()
        if s[3] == g[3] and math.hypot(s[0] - g[0], s[1] - g[1]) >= min_dist:
            out.append((s[:3], g[:3]))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--kind", choices=["petrochem", "congested", "open"], required=True)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--queries", type=int, default=200)
    ap.add_argument("--resolution", type=float, default=1.0, help="[m] per cell")
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    if not (a.resolution > 0.0 and a.resolution <= 2.0) or a.queries < 1:
        sys.exit("ffrs_sitegen: --resolution must be in (0, 2] m and --queries >= 1")
    rng = random.Random(a.seed)
    site = Site(300.0, 150.0, a.resolution)
    {"petrochem": petrochem, "congested": congested, "open": open_yard}[a.kind](site, rng)
    os.makedirs(a.out, exist_ok=True)
    site.write(a.out)
    qs = queries(site, rng, a.queries)
    with open(os.path.join(a.out, "queries.csv"), "w") as f:
        f.write("id,sx,sy,syaw,gx,gy,gyaw\n")
        for k, (s, g) in enumerate(qs):
            f.write("%d,%.4f,%.4f,%.6f,%.4f,%.4f,%.6f\n" % ((k,) + s + g))
    with open(os.path.join(a.out, "problem.yaml"), "w") as f:
        f.write("# ffrs_sitegen kind=%s seed=%d queries=%d resolution=%g\nmap: field.yaml\n"
                "robot:\n  length: 3\n  width: 2\n  rear_overhang: 0.5\nkappa_max: 0.2\n"
                "queries: queries.csv\n" % (a.kind, a.seed, a.queries, a.resolution))
    print("ffrs_sitegen: %s seed %d: %d x %d cells, %d queries -> %s" %
          (a.kind, a.seed, site.w, site.h, len(qs), a.out))


if __name__ == "__main__":
    main()
