"""Loading librotordyn.so and declaring the C embedding API (engine/api/rd_api.h).

The library is looked for, in this order:

1. ``$ROTORDYN_LIBRARY``: the path of ``librotordyn.so`` (any file name);
2. the library installed together with this package (``_config.py``, written
   by ``cmake --install``);
3. the build tree of a source checkout (``../build/librotordyn.so`` next to
   ``python/``, or ``$ROTORDYN_BUILD``);
4. the dynamic linker's search path (``ldconfig`` cache, ``LD_LIBRARY_PATH``).
"""

from __future__ import annotations

import ctypes
import ctypes.util
import os
from pathlib import Path
from typing import List

c_char_p = ctypes.c_char_p
c_double = ctypes.c_double
c_int = ctypes.c_int
c_size_t = ctypes.c_size_t
c_void_p = ctypes.c_void_p
c_bool = ctypes.c_bool
POINTER = ctypes.POINTER

SONAME = "librotordyn.so.0.1"


class DiagItem(ctypes.Structure):
    """``rd_diag_item`` of base/diag.h."""

    _fields_ = [
        ("sev", c_int),
        ("file", c_char_p),
        ("line", c_int),
        ("col", c_int),
        ("msg", c_char_p),
    ]


class RunOpts(ctypes.Structure):
    """``rd_api_run_opts`` of api/rd_api.h."""


PROGRESS_FN = ctypes.CFUNCTYPE(None, c_void_p, c_char_p, c_double, c_double, c_char_p, c_int)
CANCEL_FN = ctypes.CFUNCTYPE(c_bool, c_void_p)

RunOpts._fields_ = [
    ("outdir", c_char_p),
    ("plots", c_bool),
    ("progress", PROGRESS_FN),
    ("cancel", CANCEL_FN),
    ("ctx", c_void_p),
]


def _candidates() -> List[str]:
    out: List[str] = []
    env = os.environ.get("ROTORDYN_LIBRARY")
    if env:
        out.append(env)
    try:
        from . import _config  # type: ignore[attr-defined]

        out.append(_config.LIBRARY)
    except ImportError:
        pass
    here = Path(__file__).resolve().parent
    builds = [os.environ.get("ROTORDYN_BUILD", ""), str(here.parent.parent / "build")]
    for b in builds:
        if b:
            out.append(str(Path(b) / "librotordyn.so"))
    found = ctypes.util.find_library("rotordyn")
    if found:
        out.append(found)
    out.append(SONAME)
    return out


def _open() -> ctypes.CDLL:
    tried = []
    for c in _candidates():
        if os.sep in c and not os.path.exists(c):
            tried.append(c + " (missing)")
            continue
        try:
            return ctypes.CDLL(c)
        except OSError as e:
            tried.append(f"{c} ({e})")
    raise ImportError(
        "rotordyn: cannot find librotordyn.so; set ROTORDYN_LIBRARY to its path. Tried: "
        + "; ".join(tried)
    )


lib = _open()

_MODEL = c_void_p
_RESULT = c_void_p


def _decl(name: str, restype, *argtypes) -> None:
    f = getattr(lib, name)
    f.restype = restype
    f.argtypes = list(argtypes)


_decl("rd_api_version", c_char_p)
_decl("rd_api_model_new", _MODEL)
_decl("rd_api_model_free", None, POINTER(_MODEL))
_decl("rd_api_load_file", c_int, _MODEL, c_char_p)
_decl("rd_api_load_text", c_int, _MODEL, c_char_p, c_char_p, c_size_t, c_char_p)
_decl("rd_api_set", c_int, _MODEL, c_char_p, c_char_p)
_decl("rd_api_loaded", c_bool, _MODEL)
_decl("rd_api_ndiag", c_size_t, _MODEL)
_decl("rd_api_diag", POINTER(DiagItem), _MODEL, c_size_t)
_decl("rd_api_nerrors", c_size_t, _MODEL)
_decl("rd_api_title", c_char_p, _MODEL)
_decl("rd_api_ndof", c_size_t, _MODEL)
_decl("rd_api_nblocks", c_size_t, _MODEL)
_decl("rd_api_block", c_int, _MODEL, c_size_t, POINTER(c_char_p), POINTER(c_char_p))
_decl("rd_api_nsignals", c_size_t, _MODEL)
_decl("rd_api_signal", c_int, _MODEL, c_size_t, POINTER(c_char_p), POINTER(c_char_p))
_decl("rd_api_nanalyses", c_size_t, _MODEL)
_decl("rd_api_analysis", c_int, _MODEL, c_size_t, POINTER(c_char_p), POINTER(c_char_p))
_decl("rd_api_analysis_types", POINTER(c_char_p))
_decl("rd_api_block_types_json", c_void_p, c_char_p)
_decl("rd_api_run", c_int, _MODEL, c_char_p, POINTER(RunOpts), POINTER(_RESULT))
_decl("rd_api_run_spec", c_int, _MODEL, c_char_p, c_size_t, POINTER(RunOpts), POINTER(_RESULT))
_decl("rd_api_fit", c_int, _MODEL, c_char_p, POINTER(RunOpts), POINTER(_RESULT))
_decl("rd_api_result_free", None, POINTER(_RESULT))
_decl("rd_api_result_status", c_char_p, _RESULT)
_decl("rd_api_result_message", c_char_p, _RESULT)
_decl("rd_api_result_json", c_char_p, _RESULT)
_decl("rd_api_result_nfiles", c_size_t, _RESULT)
_decl(
    "rd_api_result_file",
    c_int,
    _RESULT,
    c_size_t,
    POINTER(c_char_p),
    POINTER(c_void_p),
    POINTER(c_size_t),
)
_decl("rd_api_result_ntables", c_size_t, _RESULT)
_decl("rd_api_table_name", c_char_p, _RESULT, c_size_t)
_decl("rd_api_table_nrows", c_size_t, _RESULT, c_size_t)
_decl("rd_api_table_ncols", c_size_t, _RESULT, c_size_t)
_decl("rd_api_table_col_name", c_char_p, _RESULT, c_size_t, c_size_t)
_decl("rd_api_table_col_unit", c_char_p, _RESULT, c_size_t, c_size_t)
_decl("rd_api_table_column", POINTER(c_double), _RESULT, c_size_t, c_size_t)
_decl("rd_api_table_col_numeric", c_bool, _RESULT, c_size_t, c_size_t)
_decl("rd_api_table_cell", c_char_p, _RESULT, c_size_t, c_size_t, c_size_t)

libc = ctypes.CDLL(None)
libc.free.argtypes = [c_void_p]
libc.free.restype = None

# rd_status.h (part of the ABI: rd_api.h RD_API_VERSION)
RD_OK = 0
RD_ENOMEM = -1
RD_EINVAL = -2
RD_EIO = -3
RD_ESOLVER = -4
RD_EINTR = -7

_decl("rd_strerror", c_char_p, c_int)


def strerror(code: int) -> str:
    """The library's one-line text for a status code."""
    return lib.rd_strerror(code).decode()
