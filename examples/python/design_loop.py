"""Design loop: the Campbell diagram of the seed paper's rotor on linear
supports (examples/linear/paper_rotor_linear.yaml) for three support
stiffnesses, with the first forward critical speed of each (where the first
forward whirl track crosses the 1x line).

    /usr/bin/python3 examples/python/design_loop.py [OUTDIR]

Writes OUTDIR/campbell_k.csv (every track of every stiffness) and, when
matplotlib is installed, OUTDIR/campbell_k.png. No file of the engine's own is
written: the results come back in memory (rotordyn.Model.run).
"""

from __future__ import annotations

import numpy as np

import rotordyn as rd
from _common import ROOT, outdir, pyplot, write_csv

STIFFNESSES = ["5e6 N/m", "1e7 N/m", "2e7 N/m"]


def first_forward_critical(table) -> float:
    """Speed [rad/s] where the lowest forward track meets frequency = speed
    (linear interpolation between the grid speeds; NaN when it does not)."""
    fwd = table["whirl"] == "forward"
    tracks = sorted(set(table["track"][fwd]))
    for tr in tracks:
        sel = fwd & (table["track"] == tr)
        w, f = table["speed"][sel], table["frequency"][sel]
        g = f - w
        i = np.nonzero((g[:-1] > 0) & (g[1:] <= 0))[0]
        if len(i):
            k = i[0]
            return float(w[k] - g[k] * (w[k + 1] - w[k]) / (g[k + 1] - g[k]))
    return float("nan")


def main() -> None:
    out = outdir("design_loop")
    netlist = ROOT / "examples/linear/paper_rotor_linear.yaml"
    rows = {"k_support[N/m]": [], "speed[rad/s]": [], "track": [], "frequency[rad/s]": [],
            "whirl": []}
    plt = pyplot()
    if plt:
        fig, ax = plt.subplots(figsize=(7, 5))
    for k in STIFFNESSES:
        camp = rd.load(netlist, set={"k_support": k}).run("campbell")
        t = camp.tables["modal_campbell.csv"].columns
        wc = first_forward_critical(t)
        print(f"k_support = {k}: first forward critical speed {wc:.1f} rad/s "
              f"({wc * 30 / np.pi:.0f} rpm), {camp.wall_s * 1e3:.0f} ms")
        n = len(t["speed"])
        rows["k_support[N/m]"] += [float(k.split()[0])] * n
        rows["speed[rad/s]"] += list(t["speed"])
        rows["track"] += [int(v) for v in t["track"]]
        rows["frequency[rad/s]"] += list(t["frequency"])
        rows["whirl"] += list(t["whirl"])
        if plt:
            fwd = t["whirl"] == "forward"
            ax.plot(t["speed"][fwd], t["frequency"][fwd], ".", ms=2, label=f"k = {k} (forward)")
    write_csv(out / "campbell_k.csv", rows)
    if plt:
        w = np.array([0, 3000.0])
        ax.plot(w, w, "k--", lw=1, label="1x")
        ax.set(xlabel="speed [rad/s]", ylabel="frequency [rad/s]", ylim=(0, 3000),
               title="Campbell diagram over support stiffness")
        ax.legend(fontsize=8)
        fig.savefig(out / "campbell_k.png", dpi=120)
        print(f"wrote {out / 'campbell_k.png'}")


if __name__ == "__main__":
    main()
