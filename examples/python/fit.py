"""A fit of an MR-fluid law to measured flow curves (examples/fit/
saberi_sam31_joint.yaml, data in examples/fit/data/) from Python: the
parameters with their standard errors, the quality of the fit, and the data
against the fitted model.

    /usr/bin/python3 examples/python/fit.py [OUTDIR]

Writes OUTDIR/fit_data.csv (data, model, residual) and the fitted fluid file,
and OUTDIR/fit.png when matplotlib is installed.
"""

from __future__ import annotations

import rotordyn as rd
from _common import ROOT, outdir, pyplot

SPEC = ROOT / "examples/fit/saberi_sam31_joint.yaml"


def main() -> None:
    out = outdir("fit")
    f = rd.fit(SPEC)
    r, u = f.results, f.result_units
    params = [k for k in r if k + "_stderr" in r]
    print(f"fit of {SPEC.name}: {r['termination']}, converged {r['converged']}, "
          f"R^2 = {r['r2']:.4f}, rms {r['rms']:.3g} Pa")
    for p in params:
        print(f"  {p:<24} {r[p]:.6g} +- {r[p + '_stderr']:.2g} {u.get(p, '')}")
    for name, text in f.files.items():
        if name != "fit.log":
            (out / name).write_text(text)
            print(f"wrote {out / name}")
    plt = pyplot()
    if plt:
        t = f.table  # fit_data.csv: field, shear_rate, shear_stress, model, residual, ...
        fig, ax = plt.subplots(figsize=(7, 5))
        ax.loglog(t["shear_rate"], t["shear_stress"], ".", ms=3, label="data")
        ax.loglog(t["shear_rate"], t["model"], "x", ms=3, label="model")
        ax.set(xlabel=f"shear rate [{f.units['shear_rate']}]", ylabel="shear stress [Pa]")
        ax.legend()
        fig.savefig(out / "fit.png", dpi=120)
        print(f"wrote {out / 'fit.png'}")


if __name__ == "__main__":
    main()
