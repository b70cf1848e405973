#!/bin/sh
# Install the Debian 12 packages rotordyn needs, when any is missing.
#   .ci/deps.sh        what building and `make run` need
#   .ci/deps.sh test   that, plus the tools only the tests use (`make test`)
# As root: apt-get. Otherwise: print the exact command and fail.
set -eu
PKGS="build-essential cmake pkg-config libceres-dev libsundials-dev libsuitesparse-dev libyaml-dev
check libfftw3-dev liblapacke-dev libplplot-dev plplot-driver-cairo
libcmark-gfm-dev libcmark-gfm-extensions-dev"
# Test-only tools, one variable per feature so that each line has one owner.
PKGS_TEST_FUZZ="clang-14 libclang-rt-14-dev"
PKGS_TEST_PYTHON="python3-numpy python3-pytest python3-venv python3-setuptools"
PKGS_TEST_MPI="libopenmpi-dev openmpi-bin"
PKGS_TEST_BROWSER="chromium"
if [ "${1:-}" = test ]; then
    PKGS="$PKGS $PKGS_TEST_FUZZ $PKGS_TEST_PYTHON $PKGS_TEST_MPI $PKGS_TEST_BROWSER"
fi
# REPORT.html's interactive charts: the npm package uplot at a pinned version,
# into .deps/ (git-ignored; CMake's RD_UPLOT_DIR points there). Without npm the
# report keeps its static figures and says so.
UPLOT_VERSION=1.6.32
ROOT=$(cd "$(dirname "$0")/.." && pwd)
if [ ! -f "$ROOT/.deps/node_modules/uplot/dist/uPlot.iife.min.js" ] ||
   ! grep -q "\"version\": \"$UPLOT_VERSION\"" "$ROOT/.deps/node_modules/uplot/package.json" 2>/dev/null; then
    if command -v npm >/dev/null 2>&1; then
        npm install --no-audit --no-fund --no-save --prefix "$ROOT/.deps" "uplot@$UPLOT_VERSION" >&2 ||
            echo "rotordyn: npm could not install uplot@$UPLOT_VERSION: REPORT.html without interactive charts" >&2
    else
        echo "rotordyn: npm not found: REPORT.html without interactive charts (uplot@$UPLOT_VERSION)" >&2
    fi
fi
missing=""
for p in $PKGS; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="$missing $p"
done
[ -z "$missing" ] && exit 0
echo "rotordyn: missing Debian packages:$missing" >&2
if [ "$(id -u)" -eq 0 ]; then
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -q
    apt-get install -y -q --no-install-recommends $missing
else
    echo "run as root:  apt-get update && apt-get install -y --no-install-recommends$missing" >&2
    exit 1
fi
