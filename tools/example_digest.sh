#!/bin/sh
# example_digest.sh BIN OUTDIR [quick]
# Runs every shipped example with the rotordyn binary BIN into OUTDIR and
# writes OUTDIR/DIGEST: per run, the summary.json with its run-dependent lines
# (paths, wall times, the binary's version line) removed, and a checksum of every CSV. Two
# digests of two builds are compared with `diff` to show that a change of
# structure left every number as it was (docs/architecture.md, "Refactoring").
# A CSV's fingerprint is taken over its numbers rounded to 9 significant digits
# (values below 1e-9 of their column's largest magnitude count as 0): the
# Campbell and mode-shape eigenvectors differ in the 12th digit between two
# runs of one binary (LAPACK's kernels round differently with the alignment of
# the heap blocks the two Campbell threads get), which is not a change.
# `quick` shortens the paper's Fig. 12/13 sweeps to the test suite's setting.
set -eu
# OpenBLAS threads make LAPACK results differ in the last digit between runs.
export OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1
BIN=$(realpath "$1"); OUT=$2; QUICK=${3:-}
ROOT=$(cd "$(dirname "$0")/.." && pwd)
mkdir -p "$OUT"; OUT=$(realpath "$OUT"); : > "$OUT/DIGEST"
cd "$ROOT"
QS=""
[ -n "$QUICK" ] && QS="--set rtol=1e-3 --set I_step=0.6A --set sweep_step=250rad/s --set refine=125rad/s --set settle=4rev --set record=2rev"
fingerprint() { # a checksum of FILE's text with its numbers rounded (see above)
    python3 - "$1" <<'PY' | sha256sum | cut -c1-16
import re, sys
num = re.compile(r'^[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$')
rows = [line.rstrip('\n').split(',') for line in open(sys.argv[1])]
big = {}
for r in rows:
    for i, v in enumerate(r):
        if num.match(v):
            big[i] = max(big.get(i, 0.0), abs(float(v)))
for r in rows:
    out = []
    for i, v in enumerate(r):
        if num.match(v):
            x = float(v)
            out.append('%.9g' % (0.0 if abs(x) < 1e-9 * big[i] else x))
        else:
            out.append(v)
    print(','.join(out))
PY
}
one() { # tag, command, args...
    tag=$1; shift
    d="$OUT/$tag"; rm -rf "$d"
    "$BIN" "$@" -o "$d" --quiet >"$d.log" 2>&1 || echo "exit $? in $tag" >>"$OUT/DIGEST"
    echo "== $tag" >>"$OUT/DIGEST"
    if [ -f "$d/summary.json" ]; then
        grep -v -E '"(path|wall_s|[a-z0-9_]*_wall_s|rotordyn|netlist|output_dir|cpu_s)"' "$d/summary.json" >>"$OUT/DIGEST"
    fi
    [ -f "$d/fit_summary.json" ] && grep -v -E '"(path|wall_s|time_s)"' "$d/fit_summary.json" >>"$OUT/DIGEST"
    for f in $(cd "$d" && find . -name '*.csv' -o -name '*.yaml' | sed 's|^\./||' | sort); do
        echo "$f $(fingerprint "$d/$f")" >>"$OUT/DIGEST"
    done
}
for f in examples/linear/*.yaml; do one "linear_$(basename "$f" .yaml)" run "$f"; done
one paper_mrd mrd examples/paper/mrd_characterisation.yaml
one paper_rotor_mrd_mrd mrd examples/paper/rotor_mrd.yaml
# shellcheck disable=SC2086
one paper_rotor_mrd run examples/paper/rotor_mrd.yaml $QS
for f in examples/fit/*.yaml; do
    if grep -q '^fit:' "$f"; then one "fit_$(basename "$f" .yaml)" fit "$f"
    else one "fitrun_$(basename "$f" .yaml)" run "$f"; fi
done
echo "digest: $OUT/DIGEST"
