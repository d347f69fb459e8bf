#!/usr/bin/env python3
"""Writes the cross-linked fibre network of issue 4, example 5, as a sectio model file.

A 2.5-D Mikado network: straight fibres of length `ell` with centres uniform in the box
[0, W] x [0, H], in-plane angles uniform in [-pi/2, pi/2), each in its own plane z = const
inside the slab |z| <= h (a fibre's z is drawn until it keeps every other fibre at least
d_min away, else the fibre is drawn again), clipped to 0 <= x <= W. Wherever two fibres
come closer than d_link (segment-segment distance in the reference geometry) they are
cross-linked by a six-dof penalty coupling at the two closest sections (arclength s on
both). Dangling ends carry no load and are only floppy cantilevers (Newton wandered in
their soft modes): every fibre is trimmed to the span between its outermost anchors
(cross-links, gripped ends), repeatedly. Fibres clipped at x = 0 are clamped there, fibres
clipped at x = W are gripped there and pulled along x by the prescribed stretch; fibres
not connected to a grip are dropped. Van der Waals attraction acts between all fibres:
the molecular SSIP (eq. 23) at cross-section order 2 with Phi regularized below R/2, a
cutoff at 12 R (tests/examples/test_crosslinked_network.cpp compares it with the
resolved law and the closed form at the network's distances).

Seeds 1-10 with these parameters (sectio run, max_cutbacks 3): 7 converge in all 10 load
steps without a cut-back; seed 5 fails in the first step, seed 9 at 3 % and seed 3 at 8 %
stretch (plain Newton without line search in a floppy random network). The example is
seed 6: 31 fibres, 42 cross-links, 5-6 Newton iterations per step.

The random numbers come from splitmix64 and every step is plain double arithmetic, so
tests/examples/test_crosslinked_network.cpp builds the same network from the same seed
in C++ and checks that network.yaml (this script's output for the default seed) is it.

    python3 gen_network.py [--seed 6] [--out FILE]   (default: network.yaml beside it)
"""
import argparse
import math
import os

MASK = (1 << 64) - 1

# Network and model parameters (tests/examples/test_crosslinked_network.cpp: same values).
P = dict(
    fibres=36,          # fibres drawn (before dropping unconnected ones)
    W=1.0, H=1.0,       # box of the fibre centres; clipped at x = 0 and x = W
    ell=0.6,            # fibre length before clipping
    ell_min=0.2,        # shorter clipped fibres are drawn again
    seg_min=0.05,       # trimmed fibres shorter than this are dropped
    h=0.05,             # slab half thickness
    radius=0.005,       # fibre radius R
    d_min=0.015,        # smallest centreline distance between two fibres (3 R)
    d_link=0.03,        # cross-link where two fibres are closer (6 R)
    z_tries=40,
    element_length=0.1,  # target element length (order 2)
    E=1.0e4, nu=0.3,
    eps_r=50.0,         # cross-link penalty, translational (~6 EA / element length)
    eps_psi=1.0e-3,     # cross-link penalty, rotational (~20 EI / element length)
    # Phi = k x^-6 (molecule pair), density 1. Weak enough that no unlinked crossing is
    # pulled into contact (the law has no repulsion): at 4x this value some seeds lose
    # Newton convergence in the first load step.
    vdw_k=-5.0e-8,
    x_reg=0.0025,       # Phi regularized below R / 2 (finite for overlapping iterates)
    resolution=2,       # cross-section quadrature order of the molecular SSIP
    cutoff=0.06,        # vdW cutoff on the centroid distance (12 R)
    stretch=0.1,        # prescribed ux of the right grips = stretch * W
    load_steps=10,
)


class SplitMix64:
    def __init__(self, seed):
        self.state = seed & MASK

    def next(self):
        self.state = (self.state + 0x9E3779B97F4A7C15) & MASK
        z = self.state
        z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & MASK
        z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & MASK
        return z ^ (z >> 31)

    def uniform(self, a, b):
        return a + (b - a) * ((self.next() >> 11) * (1.0 / 9007199254740992.0))


def sub(a, b):
    return [a[0] - b[0], a[1] - b[1], a[2] - b[2]]


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def clamp01(t):
    return 0.0 if t < 0.0 else (1.0 if t > 1.0 else t)


def closest(p1, q1, p2, q2):
    """Closest points of segments p1q1, p2q2 (Ericson, Real-Time Collision Detection 5.1.9):
    returns (t1, t2, distance) with t the segment parameters in [0, 1]."""
    d1, d2, r = sub(q1, p1), sub(q2, p2), sub(p1, p2)
    a, e, f = dot(d1, d1), dot(d2, d2), dot(d2, r)
    c, b = dot(d1, r), dot(d1, d2)
    den = a * e - b * b
    s = clamp01((b * f - c * e) / den) if den > 1e-14 * a * e else 0.0
    t = (b * s + f) / e
    if t < 0.0:
        t, s = 0.0, clamp01(-c / a)
    elif t > 1.0:
        t, s = 1.0, clamp01((b - c) / a)
    x1 = [p1[k] + d1[k] * s for k in range(3)]
    x2 = [p2[k] + d2[k] * t for k in range(3)]
    dd = sub(x1, x2)
    return s, t, math.sqrt(dot(dd, dd))


def network(seed, p=P):
    rng = SplitMix64(seed)
    fibres = []  # dict(a, b, left, right)
    draws = 0
    while len(fibres) < p["fibres"]:
        draws += 1
        if draws > 100000:
            raise RuntimeError("cannot place the fibres")
        cx, cy = rng.uniform(0.0, p["W"]), rng.uniform(0.0, p["H"])
        th = rng.uniform(-0.5 * math.pi, 0.5 * math.pi)
        c, s = math.cos(th), math.sin(th)
        t0, t1 = -0.5 * p["ell"], 0.5 * p["ell"]
        left = right = False
        if c > 1e-12:  # clip to 0 <= cx + t c <= W
            if cx + t0 * c < 0.0:
                t0, left = -cx / c, True
            if cx + t1 * c > p["W"]:
                t1, right = (p["W"] - cx) / c, True
        if t1 - t0 < p["ell_min"]:
            continue
        a2 = [cx + t0 * c, cy + t0 * s]
        b2 = [cx + t1 * c, cy + t1 * s]
        if left:
            a2[0] = 0.0
        if right:
            b2[0] = p["W"]
        placed = False
        for _ in range(p["z_tries"]):
            z = rng.uniform(-p["h"], p["h"])
            a, b = [a2[0], a2[1], z], [b2[0], b2[1], z]
            if all(closest(a, b, f["a"], f["b"])[2] >= p["d_min"] for f in fibres):
                placed = True
                break
        if placed:
            fibres.append(dict(a=a, b=b, left=left, right=right))
    # Cross-links at close approaches (arclengths on both fibres).
    links = []
    for i in range(len(fibres)):
        for j in range(i + 1, len(fibres)):
            fi, fj = fibres[i], fibres[j]
            ti, tj, dist = closest(fi["a"], fi["b"], fj["a"], fj["b"])
            if dist < p["d_link"]:
                li = math.sqrt(dot(sub(fi["b"], fi["a"]), sub(fi["b"], fi["a"])))
                lj = math.sqrt(dot(sub(fj["b"], fj["a"]), sub(fj["b"], fj["a"])))
                links.append((i, j, ti * li, tj * lj))
    # Dangling ends carry no load (only a free cantilever, floppy under vdW): trim every
    # fibre to the span between its outermost anchors (cross-links, gripped ends), drop
    # fibres with fewer than two anchors or a span below seg_min, and repeat until stable.
    alive = [True] * len(fibres)
    while True:
        changed = False
        for k, f in enumerate(fibres):
            if not alive[k]:
                continue
            s = [si for i, j, si, sj in links if i == k] + [sj for i, j, si, sj in links if j == k]
            length = math.sqrt(dot(sub(f["b"], f["a"]), sub(f["b"], f["a"])))
            if f["left"]:
                s.append(0.0)
            if f["right"]:
                s.append(length)
            if len(s) < 2 or max(s) - min(s) < p["seg_min"]:
                alive[k] = False
                links = [l for l in links if l[0] != k and l[1] != k]
                changed = True
                continue
            lo, hi = min(s), max(s)
            if lo > 1e-9 or hi < length - 1e-9:
                d = [(f["b"][c] - f["a"][c]) / length for c in range(3)]
                a = [f["a"][c] + lo * d[c] for c in range(3)]
                b = [f["a"][c] + hi * d[c] for c in range(3)]
                f["a"], f["b"] = a, b
                links = [(i, j, si - lo if i == k else si, sj - lo if j == k else sj)
                         for i, j, si, sj in links]
                changed = True
        if not changed:
            break
    # Keep the fibres connected (through links) to a grip.
    parent = list(range(len(fibres)))

    def root(k):
        while parent[k] != k:
            parent[k] = parent[parent[k]]
            k = parent[k]
        return k

    for i, j, _, _ in links:
        parent[root(i)] = root(j)
    gripped = {root(k) for k, f in enumerate(fibres) if alive[k] and (f["left"] or f["right"])}
    keep = [k for k in range(len(fibres)) if alive[k] and root(k) in gripped]
    spans = any(
        any(fibres[k]["left"] for k in keep if root(k) == r)
        and any(fibres[k]["right"] for k in keep if root(k) == r)
        for r in gripped)
    if not spans:
        raise RuntimeError("seed %d: no connected path of fibres from x = 0 to x = W" % seed)
    new = {k: n for n, k in enumerate(keep)}
    fibres = [fibres[k] for k in keep]
    links = [(new[i], new[j], si, sj) for i, j, si, sj in links if i in new and j in new]
    return fibres, links


def num(x):
    return repr(float(x))


def vec(v):
    return "[" + ", ".join(num(x) for x in v) + "]"


def write_yaml(seed, out, p=P):
    fibres, links = network(seed, p)
    L = []
    L.append("# Issue 4, example 5: cross-linked random fibre network loaded in tension.")
    L.append("# Generated by gen_network.py --seed %d (do not edit by hand): %d fibres, %d cross-links."
             % (seed, len(fibres), len(links)))
    L.append("# Clamped at x = 0, pulled along x at x = W to %g %% stretch in %d load steps; the"
             % (100 * p["stretch"], p["load_steps"]))
    L.append("# reactions per step are in result.json (steps[].reactions). residual_tolerance 1e-8:")
    L.append("# the round-off floor of this soft, bending-dominated network is 1e-10..1e-9 of its")
    L.append("# reactions. Checked by tests/examples/test_crosslinked_network.cpp.")
    L.append("title: Cross-linked fibre network in tension (seed %d)" % seed)
    L.append("beams:")
    for n, f in enumerate(fibres):
        length = math.sqrt(dot(sub(f["b"], f["a"]), sub(f["b"], f["a"])))
        ne = max(2, int(math.ceil(length / p["element_length"] - 1e-9)))
        L.append("  - name: f%02d" % n)
        L.append("    geometry: {type: line, start: %s, end: %s}" % (vec(f["a"]), vec(f["b"])))
        L.append("    elements: %d" % ne)
        L.append("    order: 2")
        L.append("    section: {shape: circle, radius: %s}" % num(p["radius"]))
        L.append("    material: {youngs_modulus: %s, poisson_ratio: %s}" % (num(p["E"]), num(p["nu"])))
    L.append("supports:")
    for n, f in enumerate(fibres):
        if f["left"]:
            L.append("  - {beam: f%02d, at: start, fix: all}" % n)
        if f["right"]:
            L.append("  - {beam: f%02d, at: end, fix: [uy, uz, rx, ry, rz]}" % n)
    L.append("prescribed:")
    for n, f in enumerate(fibres):
        if f["right"]:
            L.append("  - {beam: f%02d, at: end, dof: ux, value: %s}" % (n, num(p["stretch"] * p["W"])))
    L.append("interactions:")
    L.append("  - name: vdw")
    L.append("    between: all")
    L.append("    potential: {type: power, k: %s, m: 6, x_reg: %s}" % (num(p["vdw_k"]), num(p["x_reg"])))
    L.append("    ssip: quadrature")
    L.append("    resolution: %d" % p["resolution"])
    L.append("    density: 1.0")
    L.append("    points: 5")
    L.append("    segments: 1")
    L.append("    cutoff: %s" % num(p["cutoff"]))
    L.append("couplings:")
    for k, (i, j, si, sj) in enumerate(links):
        L.append("  - {name: link%03d, a: {beam: f%02d, at: {s: %s}}, b: {beam: f%02d, at: {s: %s}},"
                 % (k, i, num(si), j, num(sj)))
        L.append("     method: penalty, penalty: {translational: %s, rotational: %s}}"
                 % (num(p["eps_r"]), num(p["eps_psi"])))
    L.append("solver: {load_steps: %d, residual_tolerance: 1.0e-8, max_iterations: 30}" % p["load_steps"])
    L.append("output: {vtu: true}")
    with open(out, "w") as fh:
        fh.write("\n".join(L) + "\n")
    return fibres, links


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seed", type=int, default=6)
    ap.add_argument("--out", default=os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                                  "network.yaml"))
    args = ap.parse_args()
    fibres, links = write_yaml(args.seed, args.out)
    print("%s: %d fibres (%d clamped, %d pulled), %d cross-links" % (
        args.out, len(fibres), sum(f["left"] for f in fibres), sum(f["right"] for f in fibres),
        len(links)))
