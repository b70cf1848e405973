"""The Python package rotordyn (python/rotordyn) over librotordyn.so.

Results are compared with what the command line writes for the same netlist
(the CSV cells parsed as the numbers they print, summary.json's results and
stats), errors with their positions, Ctrl-C and cancel callbacks, and two
models in two threads. The model is examples/linear/jeffcott.yaml with short
analyses of our own, so that the whole file runs in seconds.
"""

from __future__ import annotations

import csv
import json
import os
import signal
import subprocess
import threading
import time
from pathlib import Path

import numpy as np
import pytest

import rotordyn as rd

SRC = Path(os.environ.get("RD_SOURCE_DIR", Path(__file__).resolve().parents[2]))
BIN = os.environ.get("ROTORDYN_BIN", str(SRC / "build" / "rotordyn"))

ANALYSES = """analyses:
  - {name: steady, type: transient, speed: $speed, t_stop: 0.2 s, dt_out: 0.5 ms,
     outputs: [disc.x, disc.y, damper.fx], file: jeffcott.csv}
  - {name: modes, type: modal, speed: {from: 0 rad/s, to: 100 rad/s, step: 50 rad/s},
     modes: 4, file: modal.csv}
  - {name: long, type: transient, speed: $speed, t_stop: 60 s, dt_out: 0.5 ms,
     outputs: [disc.x], file: long.csv}
"""


def jeffcott_text() -> str:
    src = (SRC / "examples/linear/jeffcott.yaml").read_text()
    return src[: src.index("\nanalyses:") + 1] + ANALYSES


@pytest.fixture()
def netlist(tmp_path: Path) -> Path:
    p = tmp_path / "j.yaml"
    p.write_text(jeffcott_text())
    return p


def cli_run(netlist: Path, out: Path, *args: str) -> dict:
    subprocess.run(
        [BIN, "run", str(netlist), "-o", str(out), "-q", "--no-plots", *args],
        check=True,
        capture_output=True,
    )
    return json.loads((out / "summary.json").read_text())


def read_csv(path: Path):
    with open(path, newline="") as f:
        rows = [r for r in csv.reader(f) if r and not r[0].lstrip().startswith("#")]
    return [h.strip() for h in rows[0]], rows[1:]


def split(header: str):
    return (header.split("[")[0], header.split("[")[1].rstrip("]")) if "[" in header else (header, "")


def assert_table_equals_csv(table: rd.Table, path: Path) -> None:
    header, rows = read_csv(path)
    assert list(table.columns) == [split(h)[0] for h in header]
    assert list(table.units.values()) == [split(h)[1] for h in header]
    assert len(table) == len(rows)
    for k, h in enumerate(header):
        col = table.columns[split(h)[0]]
        cells = [r[k].strip() for r in rows]
        if col.dtype.kind == "f":
            # to the printed digits: the numbers the CSV cells stand for
            np.testing.assert_array_equal(col, np.array([float(c) for c in cells]))
        else:
            assert list(col) == cells


# ---- loading and listing ----


def test_load_lists(netlist: Path) -> None:
    m = rd.load(netlist)
    assert "Jeffcott" in m.title
    assert m.ndof == 12
    assert m.blocks == {
        "shaft": "shaft.timoshenko",
        "disc": "disc.rigid",
        "unb": "unbalance",
        "damper": "damper.linear",
        "pin_l": "spring.linear",
        "pin_r": "spring.linear",
    }
    sig = m.signals
    assert sig["disc.x"] == "m" and sig["damper.fx"] == "N" and sig["shaft.n1.tx"] == "rad"
    assert "shaft.n3.x" not in sig
    assert m.analyses == {"steady": "transient", "modes": "modal", "long": "transient"}
    assert "modal" in rd.analysis_types()
    assert "12 DOFs" in repr(m)
    m.close()
    with pytest.raises(ValueError):
        m.ndof


def test_loads_and_from_dict_give_the_same_model(netlist: Path) -> None:
    a = rd.load(netlist).run("modes")
    b = rd.loads(jeffcott_text()).run("modes")
    d = {
        "netlist": 1,
        "parameters": {"speed": "200 rad/s", "c": "50 N*s/m"},
        "blocks": [
            {
                "name": "shaft",
                "type": "shaft.timoshenko",
                "params": {
                    "length": "0.5 m",
                    "diameter": "20 mm",
                    "segments": 2,
                    "E": "210 GPa",
                    "poisson": 0.3,
                    "rho": "1 kg/m^3",
                },
            },
            {"name": "disc", "type": "disc.rigid",
             "params": {"mass": "10 kg", "Id": "0.05 kg*m^2", "Ip": "0.1 kg*m^2"}},
            {"name": "unb", "type": "unbalance",
             "params": {"mass": "10 kg", "eccentricity": "0.1 mm"}},
            {"name": "damper", "type": "damper.linear", "params": {"cxx": "$c", "cyy": "$c"}},
            {"name": "pin_l", "type": "spring.linear",
             "params": {"kxx": "1e10 N/m", "kyy": "1e10 N/m"}},
            {"name": "pin_r", "type": "spring.linear", "params": {"like": "pin_l"}},
        ],
        "connections": [
            ["shaft.n1", "disc.at", "unb.at", "damper.a"],
            ["shaft.n0", "pin_l.a"],
            ["shaft.n2", "pin_r.a"],
            ["ground", "damper.b", "pin_l.b", "pin_r.b"],
        ],
        "solver": {"rtol": 1e-7, "max_order": 5},
        "analyses": [
            {"name": "modes", "type": "modal", "modes": 4, "file": "modal.csv",
             "speed": {"from": "0 rad/s", "to": "100 rad/s", "step": "50 rad/s"}}
        ],
    }
    c = rd.from_dict(d).run("modes")
    for r in (b, c):
        for k in a.table:
            np.testing.assert_array_equal(a.table[k], r.table[k])


# ---- results equal the command line's files ----


def test_transient_equals_cli(netlist: Path, tmp_path: Path) -> None:
    m = rd.load(netlist)
    res = m.run("steady")
    assert res.status == "ok" and res.type == "transient" and res.name == "steady"
    assert not (Path.cwd() / "jeffcott.csv").exists()  # nothing written
    summary = cli_run(netlist, tmp_path / "cli", "--analysis", "steady")
    assert_table_equals_csv(res.tables["jeffcott.csv"], tmp_path / "cli" / "jeffcott.csv")
    assert res.table is res.tables["jeffcott.csv"].columns
    assert res.units["disc.x"] == "m" and res.units["time"] == "s"
    entry = summary["analyses"][0]
    assert res.results == entry["results"]
    assert res.result_units == entry["units"]
    assert res.stats == entry["stats"]  # the same solver run, step by step
    assert res.stats["steps"] > 0
    assert res.files["jeffcott.csv"] == (tmp_path / "cli" / "jeffcott.csv").read_text()


def test_modal_equals_cli(netlist: Path, tmp_path: Path) -> None:
    res = rd.load(netlist).run("modes")
    summary = cli_run(netlist, tmp_path / "cli", "--analysis", "modes")
    for name in ("modal.csv", "modal_campbell.csv"):
        assert_table_equals_csv(res.tables[name], tmp_path / "cli" / name)
    assert res.table["whirl"].dtype.kind == "U"
    assert res.results == summary["analyses"][0]["results"]
    # the Jeffcott closed form (examples/linear/jeffcott.yaml): sqrt(k/m) = 251.2 rad/s
    assert res.results["frequency_1_at_first_speed"] == pytest.approx(251.2, rel=1e-3)


def test_outdir_writes_files(netlist: Path, tmp_path: Path) -> None:
    out = tmp_path / "o"
    res = rd.load(netlist).run("modes", outdir=out)
    assert (out / "modal.csv").read_text() == res.files[str(out / "modal.csv")]
    assert json.loads((out / "summary.json").read_text())["analyses"][0]["name"] == "modes"


def test_spec_runs(netlist: Path) -> None:
    m = rd.load(netlist)
    res = m.run({"name": "one", "type": "modal", "speeds": ["$speed"], "modes": 2})
    assert list(res.table["speed"]) == [200.0, 200.0]
    yaml_res = m.run("{name: two, type: modal, speeds: [$speed], modes: 2}")
    np.testing.assert_array_equal(res.table["frequency"], yaml_res.table["frequency"])


# ---- --set ----


def first_zeta(m: rd.Model) -> float:
    return float(m.run("modes").table["damping_ratio"][0])


def test_set(netlist: Path) -> None:
    m = rd.load(netlist)
    z50 = first_zeta(m)
    # zeta = c / (2 sqrt(k m)) ~ 3e-3 for the disc mode: doubling c doubles it to O(zeta^2)
    assert first_zeta(m.set({"c": "100 N*s/m"})) / z50 == pytest.approx(2.0, rel=1e-4)
    assert first_zeta(rd.load(netlist, set={"c": "100 N*s/m"})) == first_zeta(m)
    assert first_zeta(rd.load(netlist, set={"damper.cxx": "100 N*s/m",
                                            "damper.cyy": "100 N*s/m"})) == first_zeta(m)
    with pytest.raises(rd.NetlistError, match="unknown parameter 'nosuch'"):
        m.set(nosuch="1")
    with pytest.raises(rd.NetlistError):
        m.set(c="3 kg")
    assert first_zeta(m) / z50 == pytest.approx(2.0, rel=1e-4)  # kept as it was


# ---- errors ----


def test_netlist_errors_have_positions(tmp_path: Path) -> None:
    text = (
        "netlist: 1\n"
        "blocks:\n"
        "  - {name: a, type: bearing.balll}\n"
        "  - {name: b, type: spring.linear, params: {kxx: 3 kg}}\n"
    )
    with pytest.raises(rd.NetlistError) as e:
        rd.loads(text, name="bad.yaml")
    err = e.value
    assert (err.file, err.line, err.column) == ("bad.yaml", 3, 21)
    assert "did you mean 'bearing.ball'" in str(err)
    assert str(err.diagnostics[0]).startswith("bad.yaml:3:21: error: ")
    p = tmp_path / "bad.yaml"
    p.write_text(text)
    with pytest.raises(rd.NetlistError) as e:
        rd.load(p)
    assert e.value.file == str(p) and e.value.line == 3
    with pytest.raises(rd.NetlistError):
        rd.load(tmp_path / "missing.yaml")


def test_run_errors(netlist: Path) -> None:
    m = rd.load(netlist)
    with pytest.raises(rd.NetlistError, match="did you mean 'modes'"):
        m.run("mode")
    with pytest.raises(rd.NetlistError) as e:
        m.run("name: x\ntype: modal\nspeedz: [1 rad/s]\n")
    assert (e.value.file, e.value.line, e.value.column) == ("<analysis>", 3, 1)


def test_failed_analysis_raises(netlist: Path) -> None:
    m = rd.loads(jeffcott_text().replace("max_order: 5", "max_order: 5\n  max_steps: 3"))
    with pytest.raises(rd.AnalysisError) as e:
        m.run("steady")
    assert e.value.result.status == "failed" and e.value.result.message


# ---- progress, cancel, Ctrl-C ----


def test_progress_and_cancel(netlist: Path) -> None:
    m = rd.load(netlist)
    events = []
    res = m.run("steady", progress=lambda label, done, total, unit, ev: events.append((ev, done)))
    assert events[0][0] == 0 and events[-1] == (3, pytest.approx(0.2))
    assert res.status == "ok"
    res = m.run("steady", cancel=lambda: True)
    assert res.status == "partial"
    assert 1 <= len(res.table["time"]) < 401


def test_ctrl_c_cancels_and_raises(netlist: Path) -> None:
    m = rd.load(netlist)
    timer = threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT))
    t0 = time.monotonic()
    timer.start()
    with pytest.raises(KeyboardInterrupt) as e:
        m.run("long")  # 60 s of simulated time: tens of seconds of wall time
    took = time.monotonic() - t0
    timer.join()
    assert took < 10.0, took
    assert e.value.result.status == "partial"
    assert 1 <= len(e.value.result.table["time"]) < 120001
    assert m.run("modes").status == "ok"  # the model is still usable
    # the library installed no SIGINT handler of its own
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


# ---- threads ----


def test_two_models_in_two_threads(netlist: Path) -> None:
    alone = [rd.load(netlist, set={"c": c}).run("steady").table["disc.x"] for c in ("50", "80")]
    out: dict = {}

    def work(i: int, c: str) -> None:
        out[i] = rd.load(netlist, set={"c": c}).run("steady").table["disc.x"]

    th = [threading.Thread(target=work, args=(i, c)) for i, c in enumerate(("50", "80"))]
    for t in th:
        t.start()
    for t in th:
        t.join()
    for i in range(2):
        np.testing.assert_array_equal(out[i], alone[i])
    assert not np.array_equal(alone[0], alone[1])


# ---- fits, block types ----


def test_fit_equals_cli(tmp_path: Path) -> None:
    spec = SRC / "examples/fit/saberi_sam31_joint.yaml"
    res = rd.fit(spec)
    subprocess.run([BIN, "fit", str(spec), "-o", str(tmp_path), "--quiet"], check=True,
                   capture_output=True)
    cli = json.loads((tmp_path / "fit_summary.json").read_text())
    for k in ("cost", "rms", "r2", "iterations"):
        assert res.results[k] == cli[k]
    assert res.results["converged"] == ("true" if cli["converged"] else "false")
    for name, p in cli["parameters"].items():
        assert res.results[name] == p["value"]
    assert_table_equals_csv(res.tables["fit_data.csv"], tmp_path / "fit_data.csv")
    for f in res.files:
        if f != "fit.log":
            assert res.files[f] == (tmp_path / f).read_text()
    with pytest.raises(rd.NetlistError):
        rd.fit(tmp_path / "none.yaml")


def test_block_types_match_the_cli() -> None:
    types = rd.block_types()
    listing = subprocess.run([BIN, "blocks"], check=True, capture_output=True, text=True).stdout
    names = [line.split()[0] for line in listing.splitlines()[1:] if line.strip()]
    assert list(types) == names
    one = subprocess.run([BIN, "blocks", "bearing.ball"], check=True, capture_output=True,
                         text=True).stdout
    params = one.split("parameters (unit, default, allowed):\n")[1].split("\n\n")[0]
    assert [p["name"] for p in types["bearing.ball"]["params"]] == [
        line.split()[0] for line in params.splitlines()
    ]
    assert rd.describe("spring.linear").splitlines()[:2] == one_type("spring.linear")[:2]
    assert "bearing.ball" in (rd.__doc__ or "")


def one_type(name: str):
    return subprocess.run([BIN, "blocks", name], check=True, capture_output=True,
                          text=True).stdout.splitlines()


# ---- the examples (examples/python/) still run ----


@pytest.mark.parametrize(
    "name, outputs",
    [
        ("design_loop", ["campbell_k.csv"]),
        ("mrd_current", ["mrd_current.csv", "rotor_vs_current.csv"]),
        ("fit", ["fit_data.csv", "saberi_sam31.yaml"]),
    ],
)
def test_example_runs(name: str, outputs: list, tmp_path: Path) -> None:
    import sys

    env = dict(os.environ, PYTHONPATH=str(SRC / "python"), MPLBACKEND="Agg")
    p = subprocess.run([sys.executable, str(SRC / "examples/python" / f"{name}.py"),
                        str(tmp_path)], env=env, capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    for f in outputs:
        assert (tmp_path / f).stat().st_size > 0
    if name == "design_loop":  # stiffer supports, higher first critical speed
        wc = [float(line.split("critical speed ")[1].split()[0])
              for line in p.stdout.splitlines() if "critical speed" in line]
        assert len(wc) == 3 and wc[0] < wc[1] < wc[2]
