#!/bin/sh
# readme_figures.sh BIN - the figures README.md shows, into docs/figures/:
# the Campbell diagram and the Bode plot of examples/linear/paper_rotor_linear.yaml (rotordyn run,
# default figure settings); the rotor drawing comes from `rotordyn draw` (README).
set -eu
BIN=$(realpath "$1")
ROOT=$(cd "$(dirname "$0")/.." && pwd)
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
"$BIN" run "$ROOT/examples/linear/paper_rotor_linear.yaml" -o "$TMP" --quiet
mkdir -p "$ROOT/docs/figures"
cp "$TMP/modal_campbell.png" "$ROOT/docs/figures/campbell.png"
cp "$TMP/unbalance.png" "$ROOT/docs/figures/bode.png"
echo "wrote docs/figures/campbell.png docs/figures/bode.png"
