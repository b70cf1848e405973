#!/bin/sh
# Install the Debian 12 packages rotordyn needs, when any is missing.
#   .ci/deps.sh        what building and `make run` need
#   .ci/deps.sh test   that, plus the tools only the tests use (`make test`)
# As root: apt-get. Otherwise: print the exact command and fail.
set -eu
PKGS="build-essential cmake pkg-config libceres-dev libsundials-dev libsuitesparse-dev libyaml-dev
check libfftw3-dev liblapacke-dev libplplot-dev plplot-driver-cairo"
# Test-only tools, one variable per feature so that each line has one owner.
PKGS_TEST_FUZZ="clang-14 libclang-rt-14-dev"
PKGS_TEST_PYTHON=""
PKGS_TEST_MPI="libopenmpi-dev openmpi-bin"
PKGS_TEST_BROWSER=""
if [ "${1:-}" = test ]; then
    PKGS="$PKGS $PKGS_TEST_FUZZ $PKGS_TEST_PYTHON $PKGS_TEST_MPI $PKGS_TEST_BROWSER"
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
