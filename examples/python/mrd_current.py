"""The MRD current study of the seed paper (examples/paper/rotor_mrd.yaml):
the damper alone over the coil current (its `mrd_current` analysis: force,
equivalent stiffness and damping on a circular orbit), then the rotor's
vibration at a few currents from short transient runs written here as specs.

    /usr/bin/python3 examples/python/mrd_current.py [OUTDIR]

Writes OUTDIR/mrd_current.csv and OUTDIR/rotor_vs_current.csv, and PNGs when
matplotlib is installed.
"""

from __future__ import annotations

import numpy as np

import rotordyn as rd
from _common import ROOT, outdir, pyplot, write_csv

CURRENTS = ["0 A", "0.3 A", "0.6 A"]


def main() -> None:
    out = outdir("mrd_current")
    m = rd.load(ROOT / "examples/paper/rotor_mrd.yaml")
    damper = m.run("mrd_current")
    t, u = damper.table, damper.units
    cols = list(t)
    print(f"mrd_current: {len(t[cols[0]])} currents, columns {cols}")
    write_csv(out / "mrd_current.csv", {f"{c}[{u[c]}]" if u[c] else c: list(t[c]) for c in cols})
    # The rotor at three currents: 40 revolutions at 500 rad/s from rest, the
    # vibration amplitude of the disc over the last 10 (a quick look, not the
    # settled values of the paper's Fig. 12: docs/paper-reproduction.md).
    spec = {"name": "look", "type": "transient", "speed": "500 rad/s", "t_stop": "40 rev",
            "dt_out": "0.2 ms", "outputs": ["disc.x", "disc.y", "mrd_l.ecc_ratio"]}
    amp = []
    for current in CURRENTS:
        r = m.set({"I": current}).run(spec)
        time, x, y = r.table["time"], r.table["disc.x"], r.table["disc.y"]
        last = time >= time[-1] - 10 * 2 * np.pi / 500
        a = float(np.max(np.hypot(x[last] - x[last].mean(), y[last] - y[last].mean())))
        amp.append(a)
        print(f"I = {current}: disc amplitude {a * 1e6:.1f} um, max MRD eccentricity ratio "
              f"{r.table['mrd_l.ecc_ratio'].max():.3f} ({r.stats['steps']} steps)")
    write_csv(out / "rotor_vs_current.csv",
              {"I": CURRENTS, "disc_amplitude[m]": amp})
    plt = pyplot()
    if plt:
        fig, ax = plt.subplots(1, 2, figsize=(10, 4))
        ax[0].plot(t[cols[0]], t[cols[1]])
        ax[0].set(xlabel=f"{cols[0]} [{u[cols[0]]}]", ylabel=f"{cols[1]} [{u[cols[1]]}]")
        ax[1].plot([float(c.split()[0]) for c in CURRENTS], np.array(amp) * 1e6, "o-")
        ax[1].set(xlabel="I [A]", ylabel="disc amplitude [um]")
        fig.tight_layout()
        fig.savefig(out / "mrd_current.png", dpi=120)
        print(f"wrote {out / 'mrd_current.png'}")


if __name__ == "__main__":
    main()
