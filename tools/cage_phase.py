#!/usr/bin/env python3
"""cage_phase.py POINCARE.csv [--balls N] [--ratio R]

Tells a modulated period-1 orbit from a torus in a once-per-revolution
Poincare section of a rotor on ball bearings with a rotating cage
(docs/paper-reproduction.md, "Rotating against averaged cage").

With the cage at R = r_i/(r_i + r_o) of the spin angle, the ball passes force
the rotor at N R omega, incommensurate with omega, so even a stable forced
response (no new frequency: a "modulated period-1" orbit) leaves a closed
curve in the section: the sample of revolution k is a smooth function of the
ball-pass phase psi_k = 2 pi frac(N R k) (the spin angle is 2 pi k at the
sample, from phi = 0 at t = 0). A torus born at a Neimark-Sacker
bifurcation carries a third, free frequency: the samples at one psi then
differ by the size of the loop.

Measure: sort the samples by psi and take the RMS of the differences of
neighbours, over the RMS distance of the samples from their centroid. A smooth
function of psi gives about |f'| dpsi / rms (dpsi = 2 pi / n), a few per cent
for a few hundred samples; samples unrelated to psi give sqrt(2) (the control
row sorts by a phase unrelated to the cage, the golden-ratio sequence).
Also the first harmonic in psi of x and y (its share of the loop's RMS).
Plain Python (no numpy)."""
import csv
import math
import sys


def smoothness(pts, phase):
    order = sorted(range(len(pts)), key=lambda k: phase[k])
    cx = sum(p[0] for p in pts) / len(pts)
    cy = sum(p[1] for p in pts) / len(pts)
    spread = math.sqrt(sum((p[0] - cx) ** 2 + (p[1] - cy) ** 2 for p in pts) / len(pts))
    d2 = 0.0
    for a, b in zip(order, order[1:] + order[:1]):
        d2 += (pts[a][0] - pts[b][0]) ** 2 + (pts[a][1] - pts[b][1]) ** 2
    return math.sqrt(d2 / len(pts)) / spread, spread, (cx, cy)


def first_harmonic(pts, phase, c):
    """Share of the loop's mean square in the first harmonic of psi."""
    n = len(pts)
    tot = sum((p[0] - c[0]) ** 2 + (p[1] - c[1]) ** 2 for p in pts) / n
    h = 0.0
    for i in (0, 1):
        a = sum((p[i] - c[i]) * math.cos(s) for p, s in zip(pts, phase)) * 2 / n
        b = sum((p[i] - c[i]) * math.sin(s) for p, s in zip(pts, phase)) * 2 / n
        h += (a * a + b * b) / 2
    return h / tot


def main(argv):
    if len(argv) < 2:
        print(__doc__)
        return 2
    balls, ratio = 8, 59.2 / (59.2 + 70.9)  # the paper rotor's bearings
    args = argv[2:]
    while args:
        k = args.pop(0)
        if k == "--balls":
            balls = int(args.pop(0))
        elif k == "--ratio":
            ratio = float(args.pop(0))
    rows = list(csv.reader(open(argv[1])))
    data = [(float(r[0]), float(r[1]), float(r[2])) for r in rows[1:] if r]
    revs = [d[0] for d in data]
    pts = [(d[1], d[2]) for d in data]
    psi = [2 * math.pi * ((balls * ratio * k) % 1.0) for k in revs]
    ctrl = [2 * math.pi * ((0.6180339887498949 * k) % 1.0) for k in revs]
    s, spread, c = smoothness(pts, psi)
    s0, _, _ = smoothness(pts, ctrl)
    r = math.hypot(c[0], c[1])
    print("samples %d (revolutions %g..%g), ball-pass frequency %.6g x omega" %
          (len(pts), revs[0], revs[-1], balls * ratio))
    print("loop: RMS distance from the centroid %.4g m = %.3g of the centroid's radius %.4g m" %
          (spread, spread / r if r > 0 else float("nan"), r))
    print("neighbour RMS / loop RMS, sorted by the ball-pass phase: %.4f" % s)
    print("neighbour RMS / loop RMS, sorted by an unrelated phase (control): %.4f" % s0)
    print("first harmonic of the ball-pass phase: %.4f of the loop's mean square" %
          first_harmonic(pts, psi, c))
    print("verdict: %s" % ("modulated period-1 (the section is a smooth function of the "
                           "ball-pass phase)" if s < 0.2 else
                           "not a function of the ball-pass phase (torus or chaos)"))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
