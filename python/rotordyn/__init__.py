"""rotordyn from Python: rotors with magnetorheological squeeze-film dampers.

A thin layer (ctypes and numpy) over librotordyn's C embedding API
(engine/api/rd_api.h, docs/embedding.md): the same engine, netlists and
results as the ``rotordyn`` command, without files unless asked::

    import rotordyn as rd
    m = rd.load("examples/paper/rotor_mrd.yaml", set={"I": "0.3 A"})
    res = m.run("steady")          # .table: dict of numpy arrays by column
    res.units, res.results, res.stats
    camp = m.run("campbell")
    fit = rd.fit("examples/fit/saberi_sam31_joint.yaml")
    m2 = rd.loads(yaml_text)       # or rd.from_dict(d)

Errors raise NetlistError (bad input, with .file, .line, .column and
.diagnostics) or AnalysisError (a failed run, with .result). Ctrl-C stops a
running analysis at its next safe point and raises KeyboardInterrupt; a
``cancel`` callback returning True stops it with a "partial" result.
Threads: one Model per thread; models in different threads run in parallel.
The library is found through $ROTORDYN_LIBRARY, the installed prefix, the
build tree of a checkout, or the dynamic linker (rotordyn._lib).
"""

from ._core import (
    AnalysisError,
    Diagnostic,
    Model,
    NetlistError,
    Result,
    RotordynError,
    Table,
    _catalogue,
    analysis_types,
    block_types,
    describe,
    fit,
    from_dict,
    load,
    loads,
)
from ._lib import lib as _clib

__version__ = _clib.rd_api_version().decode()

__all__ = [
    "AnalysisError",
    "Diagnostic",
    "Model",
    "NetlistError",
    "Result",
    "RotordynError",
    "Table",
    "analysis_types",
    "block_types",
    "describe",
    "fit",
    "from_dict",
    "load",
    "loads",
]

try:
    __doc__ = (__doc__ or "") + _catalogue()
except Exception:  # the catalogue is documentation only
    pass
