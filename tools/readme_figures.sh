#!/bin/sh
# readme_figures.sh BIN - the figures README.md shows, into docs/img/:
# the Campbell diagram, the Bode plot and the orbit of examples/linear/paper_rotor_linear.yaml
# (rotordyn run, default figure settings).
set -eu
BIN=$(realpath "$1")
ROOT=$(cd "$(dirname "$0")/.." && pwd)
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
"$BIN" run "$ROOT/examples/linear/paper_rotor_linear.yaml" -o "$TMP" --quiet
mkdir -p "$ROOT/docs/img"
cp "$TMP/modal_campbell.png" "$ROOT/docs/img/campbell.png"
cp "$TMP/unbalance.png" "$ROOT/docs/img/bode.png"
cp "$TMP/steady_orbit_disc.png" "$ROOT/docs/img/orbit.png"
echo "wrote docs/img/campbell.png docs/img/bode.png docs/img/orbit.png"
