"""Models, runs, results and errors over the C embedding API (see __init__)."""

from __future__ import annotations

import ctypes
import json
import os
import signal
import threading
from dataclasses import dataclass, field
from typing import Any, Callable, Dict, List, Mapping, Optional, Tuple, Union

import numpy as np

from . import _lib
from ._lib import lib

PathLike = Union[str, "os.PathLike[str]"]
ProgressFn = Callable[[str, float, float, str, int], Any]
CancelFn = Callable[[], bool]

_SEVERITY = {0: "error", 1: "warning", 2: "note", 3: "info"}


def _b(s: Optional[Union[str, "os.PathLike[str]"]]) -> Optional[bytes]:
    return None if s is None else os.fsencode(s)


def _s(b: Optional[bytes]) -> str:
    return "" if b is None else b.decode("utf-8", "replace")


# ---- errors ----


@dataclass(frozen=True)
class Diagnostic:
    """One message of the library: ``file:line:col: severity: message``.

    ``line`` and ``column`` are 1-based, 0 when unknown; ``file`` is None when
    the message has no place (a run's error).
    """

    severity: str
    file: Optional[str]
    line: int
    column: int
    message: str

    def __str__(self) -> str:
        where = self.file or "rotordyn"
        if self.line:
            where += f":{self.line}"
            if self.column:
                where += f":{self.column}"
        sev = "" if self.severity == "info" else f" {self.severity}:"
        return f"{where}:{sev} {self.message}"


class RotordynError(Exception):
    """An error of the library; ``diagnostics`` holds every message of the call."""

    def __init__(self, message: str, diagnostics: Optional[List[Diagnostic]] = None):
        self.diagnostics: List[Diagnostic] = list(diagnostics or [])
        errors = [d for d in self.diagnostics if d.severity == "error"]
        text = "\n".join(str(d) for d in errors) if errors else message
        super().__init__(text)


class NetlistError(RotordynError):
    """Bad input: a netlist, a ``set`` value, an analysis spec or a fit spec.

    ``file``, ``line`` and ``column`` are those of the first error (line and
    column 1-based, 0 when unknown); ``diagnostics`` has all of them, as the
    command line prints them.
    """

    def __init__(self, message: str, diagnostics: Optional[List[Diagnostic]] = None):
        super().__init__(message, diagnostics)
        first = next((d for d in self.diagnostics if d.severity == "error"), None)
        self.file: Optional[str] = first.file if first else None
        self.line: int = first.line if first else 0
        self.column: int = first.column if first else 0


class AnalysisError(RotordynError):
    """An analysis or a fit failed; ``result`` holds what it produced."""

    def __init__(self, message: str, diagnostics: List[Diagnostic], result: "Result"):
        super().__init__(message, diagnostics)
        self.result = result


# ---- results ----


@dataclass
class Table:
    """One CSV output as columns: ``columns[name]`` is a numpy array (float,
    or str for a column that is not all numbers), ``units[name]`` its SI unit
    ("" when none), in the file's column order."""

    name: str
    columns: Dict[str, np.ndarray]
    units: Dict[str, str]

    def __getitem__(self, col: str) -> np.ndarray:
        return self.columns[col]

    def __len__(self) -> int:
        return len(next(iter(self.columns.values()))) if self.columns else 0


@dataclass
class Result:
    """What one analysis (or fit) produced, in memory.

    ``table`` and ``units``: the analysis's main CSV (columns by name, SI
    units); ``tables``: every CSV by file name; ``results`` and
    ``result_units``: the results of summary.json (SI numbers or text);
    ``stats``: the solver statistics (empty for frequency-domain analyses);
    ``summary``: the whole summary.json entry; ``files``: every output's text
    by path; ``status``: "ok", "partial" (cancelled) or "failed".
    """

    name: str
    type: str
    status: str
    message: str
    summary: Dict[str, Any]
    tables: Dict[str, Table] = field(default_factory=dict)
    files: Dict[str, str] = field(default_factory=dict)
    diagnostics: List[Diagnostic] = field(default_factory=list)

    @property
    def table(self) -> Dict[str, np.ndarray]:
        t = self._main()
        return t.columns if t else {}

    @property
    def units(self) -> Dict[str, str]:
        t = self._main()
        return t.units if t else {}

    @property
    def results(self) -> Dict[str, Union[float, str, None]]:
        return dict(self.summary.get("results", {}))

    @property
    def result_units(self) -> Dict[str, str]:
        return dict(self.summary.get("units", {}))

    @property
    def stats(self) -> Dict[str, Any]:
        return dict(self.summary.get("stats", {}))

    @property
    def warnings(self) -> List[str]:
        return list(self.summary.get("warnings", []))

    @property
    def wall_s(self) -> float:
        return float(self.summary.get("wall_s", 0.0))

    def _main(self) -> Optional[Table]:
        for f in self.summary.get("files", []):
            p = f.get("path", "")
            p = p[2:] if p.startswith("./") else p
            if p in self.tables:
                return self.tables[p]
        return next(iter(self.tables.values()), None)

    def __repr__(self) -> str:
        return (
            f"<rotordyn.Result {self.type} '{self.name}' {self.status}: "
            f"{len(self.results)} results, tables {list(self.tables)}>"
        )


def _column(res: int, i: int, c: int, nrows: int) -> np.ndarray:
    if lib.rd_api_table_col_numeric(res, i, c):
        ptr = lib.rd_api_table_column(res, i, c)
        if nrows == 0:
            return np.zeros(0)
        return np.ctypeslib.as_array(ptr, shape=(nrows,)).copy()
    return np.array([_s(lib.rd_api_table_cell(res, i, r, c)) for r in range(nrows)], dtype=str)


def _result_from(res: int, diags: List[Diagnostic]) -> Result:
    summary = json.loads(_s(lib.rd_api_result_json(res)))
    r = Result(
        name=summary.get("name", ""),
        type=summary.get("type", ""),
        status=_s(lib.rd_api_result_status(res)),
        message=_s(lib.rd_api_result_message(res)),
        summary=summary,
        diagnostics=diags,
    )
    for i in range(lib.rd_api_result_ntables(res)):
        nrows, ncols = lib.rd_api_table_nrows(res, i), lib.rd_api_table_ncols(res, i)
        cols: Dict[str, np.ndarray] = {}
        units: Dict[str, str] = {}
        for c in range(ncols):
            name = _s(lib.rd_api_table_col_name(res, i, c))
            cols[name] = _column(res, i, c, nrows)
            units[name] = _s(lib.rd_api_table_col_unit(res, i, c))
        tname = _s(lib.rd_api_table_name(res, i))
        r.tables[tname] = Table(tname, cols, units)
    for i in range(lib.rd_api_result_nfiles(res)):
        path, text, n = ctypes.c_char_p(), ctypes.c_void_p(), ctypes.c_size_t()
        lib.rd_api_result_file(res, i, ctypes.byref(path), ctypes.byref(text), ctypes.byref(n))
        r.files[_s(path.value)] = ctypes.string_at(text.value, n.value).decode("utf-8", "replace")
    return r


# ---- runs: callbacks, Ctrl-C ----


class _Run:
    """The callbacks of one C call and Ctrl-C.

    While a C call runs, Python's own SIGINT handler cannot run (it runs
    between bytecodes of the main thread). So for the duration of the call
    the package puts in a handler that only notes the signal; the cancel
    callback, polled by the C loops about every 20 ms, executes bytecode in
    the main thread, which lets that handler run, and then answers "stop".
    The run ends at its next safe point with partial results, the previous
    handler is put back, and KeyboardInterrupt is raised (or the previous
    handler called, when it was not Python's default). The library itself
    installs no handler."""

    def __init__(self, progress: Optional[ProgressFn], cancel: Optional[CancelFn]):
        self.user_progress, self.user_cancel = progress, cancel
        self.interrupted = False
        self.error: Optional[BaseException] = None
        self.c_progress = _lib.PROGRESS_FN(self._progress) if progress else _lib.PROGRESS_FN()
        self.c_cancel = _lib.CANCEL_FN(self._cancel)
        self.previous: Any = None
        self.main = threading.current_thread() is threading.main_thread()

    def _on_sigint(self, signum: int, frame: Any) -> None:
        self.interrupted = True

    def __enter__(self) -> "_Run":
        if self.main:
            try:
                self.previous = signal.signal(signal.SIGINT, self._on_sigint)
            except ValueError:  # not the main interpreter
                self.main = False
        return self

    def __exit__(self, *exc: Any) -> None:
        if self.main:
            signal.signal(signal.SIGINT, self.previous)

    def _progress(self, ctx, label, done, total, unit, event) -> None:
        if self.error is not None:
            return
        try:
            self.user_progress(_s(label), done, total, _s(unit), event)  # type: ignore[misc]
        except BaseException as e:  # raised again after the C call
            self.error = e

    def _cancel(self, ctx) -> bool:
        if self.interrupted or self.error is not None:
            return True
        try:
            if self.user_cancel is not None and self.user_cancel():
                return True
        except BaseException as e:
            self.error = e
            return True
        return self.interrupted

    def opts(self, outdir: Optional[PathLike], plots: bool) -> _lib.RunOpts:
        return _lib.RunOpts(_b(outdir), bool(plots), self.c_progress, self.c_cancel, None)

    def after(self, result: Optional["Result"] = None) -> None:
        """Raise what the callbacks caught; a KeyboardInterrupt carries the
        partial result as ``.result``."""
        if self.error is not None:
            raise self.error
        if not self.interrupted:
            return
        prev = self.previous
        if callable(prev) and prev is not signal.default_int_handler:
            prev(signal.SIGINT, None)
            return
        e = KeyboardInterrupt()
        e.result = result  # type: ignore[attr-defined]
        raise e


# ---- models ----


class Model:
    """A netlist and its model (rd.load, rd.loads, rd.from_dict).

    One model belongs to one thread at a time: calls on it are serialised by
    a lock, and two models run in parallel in two threads (the C calls release
    the interpreter's lock). Figures (``plots=True``) and fits take
    process-wide locks in the library.
    """

    def __init__(self) -> None:
        self._h = ctypes.c_void_p(lib.rd_api_model_new())
        if not self._h:
            raise MemoryError("rotordyn: out of memory")
        self._lock = threading.RLock()
        self.diagnostics: List[Diagnostic] = []

    # lifetime
    def close(self) -> None:
        """Release the C model now (also done when the object is collected)."""
        with self._lock:
            if self._h:
                lib.rd_api_model_free(ctypes.byref(self._h))

    def __del__(self) -> None:
        try:
            self.close()
        except Exception:
            pass

    def __enter__(self) -> "Model":
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()

    def _handle(self) -> ctypes.c_void_p:
        if not self._h:
            raise ValueError("rotordyn: the model is closed")
        return self._h

    def _diags(self) -> List[Diagnostic]:
        out = []
        h = self._handle()
        for i in range(lib.rd_api_ndiag(h)):
            it = lib.rd_api_diag(h, i).contents
            out.append(
                Diagnostic(
                    _SEVERITY.get(it.sev, "error"),
                    _s(it.file) if it.file else None,
                    it.line,
                    it.col,
                    _s(it.msg),
                )
            )
        self.diagnostics = out
        return out

    def _check(self, rc: int, what: str) -> None:
        diags = self._diags()
        if rc == _lib.RD_EINVAL:
            raise NetlistError(f"rotordyn: {what}: invalid input", diags)
        if rc == _lib.RD_ENOMEM:
            raise MemoryError(f"rotordyn: {what}: out of memory")
        if rc != _lib.RD_OK:
            raise RotordynError(f"rotordyn: {what}: {_lib.strerror(rc)}", diags)

    # loading
    def _load_file(self, path: PathLike) -> None:
        with self._lock:
            self._check(lib.rd_api_load_file(self._handle(), _b(path)), f"load {path}")

    def _load_text(self, text: str, name: str, folder: Optional[PathLike]) -> None:
        data = text.encode()
        with self._lock:
            rc = lib.rd_api_load_text(self._handle(), _b(name), data, len(data), _b(folder))
            self._check(rc, f"load {name}")

    def set(self, values: Optional[Mapping[str, Any]] = None, **kw: Any) -> "Model":
        """Set parameters as ``rotordyn run --set`` does and rebuild the model:
        ``m.set({"I": "0.3 A", "mrd_l.current": "0.2 A"})``. Values are text
        with units ("0.3 A"); a number is taken as written, in SI. A bad value
        raises NetlistError and leaves the model as it was. Returns self."""
        items = dict(values or {})
        items.update(kw)
        with self._lock:
            for k, v in items.items():
                rc = lib.rd_api_set(self._handle(), _b(str(k)), _b(_value_text(v)))
                self._check(rc, f"set {k}={v}")
        return self

    # what it has
    @property
    def title(self) -> str:
        """The netlist's title ("" when none)."""
        return _s(lib.rd_api_title(self._handle()))

    @property
    def ndof(self) -> int:
        """Second-order degrees of freedom of the model."""
        return int(lib.rd_api_ndof(self._handle()))

    def _pairs(self, count: Callable, get: Callable) -> List[Tuple[str, str]]:
        h = self._handle()
        out = []
        for i in range(count(h)):
            a, b = ctypes.c_char_p(), ctypes.c_char_p()
            get(h, i, ctypes.byref(a), ctypes.byref(b))
            out.append((_s(a.value), _s(b.value)))
        return out

    @property
    def blocks(self) -> Dict[str, str]:
        """The blocks: name -> type ("bearing.ball"), in netlist order."""
        with self._lock:
            return dict(self._pairs(lib.rd_api_nblocks, lib.rd_api_block))

    @property
    def signals(self) -> Dict[str, str]:
        """Every signal an analysis may record: name -> SI unit."""
        with self._lock:
            return dict(self._pairs(lib.rd_api_nsignals, lib.rd_api_signal))

    @property
    def analyses(self) -> Dict[str, str]:
        """The netlist's analyses: name -> type."""
        with self._lock:
            return dict(self._pairs(lib.rd_api_nanalyses, lib.rd_api_analysis))

    # runs
    def run(
        self,
        analysis: Union[str, Mapping[str, Any]],
        *,
        outdir: Optional[PathLike] = None,
        plots: bool = False,
        progress: Optional[ProgressFn] = None,
        cancel: Optional[CancelFn] = None,
    ) -> Result:
        """Run one analysis and return its Result, in memory.

        ``analysis``: the name of one of the netlist's analyses ("steady"), or
        a spec of one as a dict (or YAML text) written like an entry of
        ``analyses:`` ({"name": "c", "type": "modal", "speeds": [...]}).
        ``outdir``: also write the files (and summary.json) there, as
        ``rotordyn run -o`` does; ``plots``: figures too (needs outdir).
        ``progress(label, done, total, unit, event)`` is called during long
        runs; ``cancel()`` is polled (about every 20 ms): True stops the run,
        which returns a "partial" result. Ctrl-C stops it the same way and
        then raises KeyboardInterrupt. A failed analysis raises AnalysisError
        (with its result), bad input NetlistError."""
        run = _Run(progress, cancel)
        opts = run.opts(outdir, plots)
        res = ctypes.c_void_p()
        with self._lock, run:
            h = self._handle()
            if isinstance(analysis, str) and not _looks_like_spec(analysis):
                rc = lib.rd_api_run(h, analysis.encode(), ctypes.byref(opts), ctypes.byref(res))
                what = f"analysis '{analysis}'"
            else:
                text = analysis if isinstance(analysis, str) else json.dumps(analysis, indent=1)
                data = text.encode()
                rc = lib.rd_api_run_spec(
                    h, data, len(data), ctypes.byref(opts), ctypes.byref(res)
                )
                what = "analysis spec"
        return self._finish(rc, res, run, what)

    def _finish(self, rc: int, res: ctypes.c_void_p, run: _Run, what: str) -> Result:
        with self._lock:
            return self._finish_locked(rc, res, run, what)

    def _finish_locked(self, rc: int, res: ctypes.c_void_p, run: _Run, what: str) -> Result:
        diags = self._diags()
        if not res:
            run.after()
            self._check(rc, what)
            raise RotordynError(f"rotordyn: {what}: no result", diags)
        try:
            result = _result_from(res.value, diags)  # type: ignore[arg-type]
        finally:
            lib.rd_api_result_free(ctypes.byref(res))
        run.after(result)
        if result.status == "failed":
            raise AnalysisError(f"rotordyn: {what} failed: {result.message}", diags, result)
        return result

    def __repr__(self) -> str:
        if not self._h:
            return "<rotordyn.Model closed>"
        return f"<rotordyn.Model '{self.title}': {self.ndof} DOFs, analyses {list(self.analyses)}>"


def _looks_like_spec(s: str) -> bool:
    return any(ch in s for ch in ":{\n")


def _value_text(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return repr(v)
    return str(v)


def load(path: PathLike, set: Optional[Mapping[str, Any]] = None) -> Model:
    """Load the netlist file at ``path`` with parameters ``set`` (as
    ``rotordyn run --set``: {"I": "0.3 A"}) and build its model. Relative
    paths inside the netlist are read from its folder. Raises NetlistError
    with every error of the file (``.file``, ``.line``, ``.column`` of the
    first)."""
    m = Model()
    if set:
        m.set(set)
    m._load_file(path)
    return m


def loads(
    text: str,
    set: Optional[Mapping[str, Any]] = None,
    name: str = "<string>",
    folder: Optional[PathLike] = None,
) -> Model:
    """Load a netlist from YAML text (``name`` stands for the file in
    messages; relative paths are read from ``folder``, default the current
    one). As load otherwise."""
    m = Model()
    if set:
        m.set(set)
    m._load_text(text, name, folder)
    return m


def from_dict(
    d: Mapping[str, Any],
    set: Optional[Mapping[str, Any]] = None,
    folder: Optional[PathLike] = None,
) -> Model:
    """Build a model from a netlist written as Python data (the YAML schema as
    dicts and lists: {"netlist": 1, "blocks": [...], ...}). Quantities are
    strings with units ("30 mm") or SI numbers. Messages point into the JSON
    text it is written as (name "<dict>")."""
    return loads(json.dumps(d, indent=1), set=set, name="<dict>", folder=folder)


def fit(
    spec: PathLike,
    *,
    outdir: Optional[PathLike] = None,
    plots: bool = False,
) -> Result:
    """Run a fit spec (netlist-schema §6) as ``rotordyn fit`` does, in memory.

    ``results``: every fitted parameter in its unit, NAME_stderr, cost, rms,
    max_residual, r2, iterations, converged; ``table``: fit_data.csv (data,
    model, residual); ``files``: the fluid file, fit_summary.json, fit.log.
    Fits are serialised process-wide (the fitter captures file descriptors 1
    and 2 while it runs)."""
    m = Model()
    try:
        run = _Run(None, None)
        opts = run.opts(outdir, plots)
        res = ctypes.c_void_p()
        with m._lock, run:
            rc = lib.rd_api_fit(m._handle(), _b(spec), ctypes.byref(opts), ctypes.byref(res))
        return m._finish(rc, res, run, f"fit {spec}")
    finally:
        m.close()


# ---- block types ----


def block_types() -> Dict[str, Dict[str, Any]]:
    """The block types by name, each {"doc", "ports", "params", "signals"},
    from the same tables as ``rotordyn blocks`` (params: name, unit, default
    in SI or "required"/"optional", allowed range, doc)."""
    p = lib.rd_api_block_types_json(None)
    if not p:
        raise MemoryError("rotordyn: out of memory")
    try:
        items = json.loads(ctypes.string_at(p).decode())
    finally:
        _lib.libc.free(p)
    return {t["name"]: t for t in items}


def analysis_types() -> List[str]:
    """The analysis types a netlist or a spec may use."""
    arr = lib.rd_api_analysis_types()
    out, i = [], 0
    while arr[i]:
        out.append(_s(arr[i]))
        i += 1
    return out


def describe(type_name: str) -> str:
    """The text of one block type: doc, ports, parameters (unit, default,
    allowed, doc) and signals, as ``rotordyn blocks TYPE`` lists them."""
    t = block_types()[type_name]
    lines = [t["name"], "  " + t["doc"], "", "ports:"]
    if not t["ports"]:
        lines.append("  n0..nN (rotor4: x, y, tx, ty), set by the parameters")
    for p in t["ports"]:
        lines.append(f"  {p['name']:<10} {p['kind']:<7} {p['doc']}")
    lines += ["", "parameters (unit, default, allowed):"]
    for p in t["params"]:
        d = p["default"]
        d = d if isinstance(d, str) else f"{d:g}"
        lines.append(
            f"  {p['name']:<22} {p['unit'] or '-':<10} {d:<10} {p['allowed']:<14} {p['doc']}"
        )
    lines += ["", "signals:", "  x, y [m], fx, fy [N], PORT.DOF (x y tx ty vx vy vtx vty)"]
    for s in t["signals"]:
        lines.append(f"  {s['name']:<14} [{s['unit']}] {s['doc']}")
    return "\n".join(lines)


def _catalogue() -> str:
    """The module docstring's list of block types (help(rotordyn))."""
    parts = ["", "BLOCK TYPES (rotordyn.describe(TYPE) for one; from `rotordyn blocks`)", ""]
    for name, t in block_types().items():
        parts.append(f"{name}: {t['doc']}")
        for p in t["params"]:
            d = p["default"]
            d = d if isinstance(d, str) else f"{d:g}"
            unit = f" [{p['unit']}]" if p["unit"] else ""
            parts.append(f"    {p['name']}{unit} = {d}: {p['doc']}")
        parts.append("")
    parts.append("ANALYSIS TYPES: " + ", ".join(analysis_types()))
    return "\n".join(parts)
