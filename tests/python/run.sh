#!/bin/sh
# run.sh SOURCE_DIR BUILD_DIR - the Python package (python/rotordyn) under
# Debian's python3 with pytest (tests/python/test_*.py), against the built
# librotordyn.so and rotordyn binary. Debian's python3 is named by its full
# path: another python3 (pyenv, without numpy) may come first on PATH.
# Exit 77 (CTest: skipped) when python3-numpy or python3-pytest is missing.
set -eu
SRC=$1; BUILD=$2
PY=${RD_PYTHON:-/usr/bin/python3}
if ! "$PY" -c 'import numpy, pytest' 2>/dev/null; then
    echo "test_python skipped: $PY lacks numpy or pytest (.ci/deps.sh test installs PKGS_TEST_PYTHON)"
    exit 77
fi
export ROTORDYN_LIBRARY="$BUILD/librotordyn.so" ROTORDYN_BIN="$BUILD/rotordyn"
export PYTHONPATH="$SRC/python" PYTHONDONTWRITEBYTECODE=1 RD_SOURCE_DIR="$SRC"
# in a scratch folder: an in-memory run that wrote a file would show there
W="$BUILD/tests/python_tmp"; rm -rf "$W"; mkdir -p "$W"; cd "$W"
exec "$PY" -m pytest -q -p no:cacheprovider "$SRC/tests/python"
