#!/bin/sh
# run.sh BUILD [SECONDS] - run every libFuzzer harness of BUILD (configured
# with -DRD_FUZZ=ON, `make fuzz`) for SECONDS each [30] under ASan+UBSan.
# Each harness keeps the inputs it finds in BUILD/fuzz/corpus/NAME and starts
# from a seed corpus of the repository's own files (read, never written):
#   fuzz_netlist   examples/linear examples/paper tests/netlists tests/data
#   fuzz_fluid     examples/fluids
#   fuzz_fit_spec  examples/fit
#   fuzz_csv       examples/fit/data
# A crash, sanitizer report, leak or an input slower than 20 s fails the run;
# the input is saved as BUILD/fuzz/artifacts/NAME-crash-... (reproduce with
# `BUILD/tests/fuzz/NAME FILE`). Exit 0 when every harness ran clean.
set -eu
B=$1; T=${2:-30}
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export LSAN_OPTIONS=suppressions=$ROOT/.ci/lsan.supp
export OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1
B=$(cd "$B" && pwd)
mkdir -p "$B/fuzz/artifacts"
rm -rf "$B/fuzz/tmp"; mkdir -p "$B/fuzz/tmp"
export TMPDIR=$B/fuzz/tmp # the harnesses' scratch folders (fuzz_util.c)
status=0
for spec in "fuzz_netlist:examples/linear examples/paper tests/netlists tests/data" \
            "fuzz_fluid:examples/fluids" "fuzz_fit_spec:examples/fit" \
            "fuzz_csv:examples/fit/data"; do
    name=${spec%%:*}; seeds=""
    for s in ${spec#*:}; do seeds="$seeds $ROOT/$s"; done
    corpus=$B/fuzz/corpus/$name
    mkdir -p "$corpus"
    echo "fuzz: $name for $T s (corpus $corpus, seeds:${seeds})"
    # shellcheck disable=SC2086
    if ! "$B/tests/fuzz/$name" -max_total_time="$T" -timeout=20 -rss_limit_mb=2048 \
            -max_len=16384 -dict="$ROOT/tests/fuzz/yaml.dict" -print_final_stats=1 \
            -artifact_prefix="$B/fuzz/artifacts/$name-" "$corpus" $seeds \
            > "$B/fuzz/$name.log" 2>&1; then
        echo "fuzz: $name FAILED (log $B/fuzz/$name.log):" >&2
        tail -40 "$B/fuzz/$name.log" >&2
        status=1
    else
        grep -E "^stat::number_of_executed_units|^Done" "$B/fuzz/$name.log" | tr '\n' ' '
        echo
    fi
done
exit $status
