#!/bin/sh
# check_layers.sh LAYERS_TXT [--graph]
# The layer rule of docs/architecture.md, checked on the sources and on the
# compiled objects. LAYERS_TXT is BUILD/layers/layers.txt, written by CMake:
# one line per layer, "name folder | layers it may use | its object files".
#  1. the table is ordered: a layer uses only layers listed before it (no cycle);
#  2. every #include "..." of a layer's files names a layer ("model/model.h"),
#     one the layer may use (or itself), and no "../";
#  3. every symbol a layer's objects need (nm -u) that another layer defines is
#     defined by a layer it may use: no call reaches up;
#  4. the library never prints: the .c files of every layer but cli (comments
#     and literals left out) name neither stderr nor stdout and call no printf,
#     puts or perror, and their objects need none of these symbols. Messages go
#     to the sinks of base/diag.h and base/progress.h; only cli/ writes to the
#     terminal (docs/architecture.md);
#  5. each third-party library is included by the one layer that links it
#     (THIRD_PARTY below; the same table as RD_DEPS_* in CMakeLists.txt).
# --graph prints the folder-level include graph (layer -> layers it includes).
# Exit 0 when all hold, 1 with one line per violation otherwise.
set -eu
TABLE=$1; GRAPH=${2:-}
ROOT=$(cd "$(dirname "$0")/.." && pwd)
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
# Comments become blank (their newlines kept, so line numbers stay), string and
# character literals empty.
STRIP='s{(/\*.*?\*/)|(//[^\n]*)|("(?:\\.|[^"\\\n])*")|(\x27(?:\\.|[^\x27\\\n])*\x27)}{defined $1 ? ($1 =~ tr/\n//cdr) : defined $3 ? q("") : defined $4 ? chr(39) x 2 : ""}gse'
PRINTS='\b(stderr|stdout)\b|\b(v?printf|puts|perror|putchar)[[:space:]]*\('
PRINT_SYMS='stderr|stdout|v?printf|puts|perror|putchar|__printf_chk'
# header prefix -> the one layer that may include it
THIRD_PARTY="yaml.h:io plplot.h:plot mpi.h:solvers lapacke.h:solvers fftw3.h:solvers ceres/:solvers ida/:solvers idas/:solvers
nvector/:solvers sundials/:solvers sunlinsol/:solvers sunmatrix/:solvers"
bad=0; seen=""
while IFS='|' read -r head deps objs; do
    name=$(echo "$head" | awk '{print $1}'); dir=$(echo "$head" | awk '{print $2}')
    deps=$(echo "$deps" | xargs)
    for dep in $deps; do
        case " $seen " in *" $dep "*) ;; *) echo "layers: $name uses $dep, which is not below it"; bad=1;; esac
    done
    seen="$seen $name"
    echo "$name $deps" > "$tmp/deps.$name"
    # 2. includes
    used=""
    for f in "$ROOT/$dir"/*.c "$ROOT/$dir"/*.h; do
        [ -f "$f" ] || continue
        grep -n '^[[:space:]]*#[[:space:]]*include[[:space:]]*"' "$f" | while IFS= read -r line; do
            inc=$(echo "$line" | sed 's/.*include[[:space:]]*"\([^"]*\)".*/\1/')
            n=${line%%:*}
            case "$inc" in
                ../*|*/../*) echo "${f#"$ROOT"/}:$n: include reaches out of its folder: \"$inc\"";;
                */*) l=${inc%%/*}
                     case " $name $deps " in *" $l "*) ;;
                         *) echo "${f#"$ROOT"/}:$n: layer $name may not include \"$inc\"";; esac;;
                *) echo "${f#"$ROOT"/}:$n: include without its layer: \"$inc\"";;
            esac
        done >> "$tmp/violations"
        grep -h '^[[:space:]]*#[[:space:]]*include[[:space:]]*"[a-z_]*/' "$f" |
            sed 's/.*include[[:space:]]*"\([a-z_]*\)\/.*/\1/' >> "$tmp/inc.$name" || true
    done
    [ -f "$tmp/inc.$name" ] && sort -u "$tmp/inc.$name" | grep -v "^$name\$" | tr '\n' ' ' > "$tmp/graph.$name" || : > "$tmp/graph.$name"
    # 5. third-party headers
    for f in "$ROOT/$dir"/*.c "$ROOT/$dir"/*.h; do
        [ -f "$f" ] || continue
        for tp in $THIRD_PARTY; do
            hdr=${tp%%:*}; owner=${tp##*:}
            [ "$owner" = "$name" ] && continue
            grep -n "^[[:space:]]*#[[:space:]]*include[[:space:]]*<$hdr" "$f" | while IFS= read -r line; do
                echo "${f#"$ROOT"/}:${line%%:*}: <$hdr...> belongs to layer $owner, not $name"
            done >> "$tmp/violations" || true
        done
    done
    # 3. symbols
    : > "$tmp/def.$name"; : > "$tmp/und.$name"
    for o in $objs; do
        nm -g --defined-only "$o" | awk '{print $3}' >> "$tmp/def.$name"
        nm -u "$o" | awk '{print $2}' >> "$tmp/und.$name"
    done
    sort -u -o "$tmp/def.$name" "$tmp/def.$name"; sort -u -o "$tmp/und.$name" "$tmp/und.$name"
    # 4. printing
    if [ "$name" != cli ]; then
        for f in "$ROOT/$dir"/*.c; do
            [ -f "$f" ] || continue
            perl -0777 -pe "$STRIP" "$f" | grep -nE "$PRINTS" | while IFS= read -r line; do
                echo "${f#"$ROOT"/}:${line%%:*}: library code prints (only cli/ writes to stdout/stderr): $(echo "${line#*:}" | sed 's/^[[:space:]]*//')"
            done >> "$tmp/violations" || true
        done
        grep -xE "$PRINT_SYMS" "$tmp/und.$name" | while read -r sym; do
            echo "layers: $name uses $sym: only cli/ writes to stdout/stderr"
        done >> "$tmp/violations" || true
    fi
done < "$TABLE"
[ -f "$tmp/violations" ] && [ -s "$tmp/violations" ] && { cat "$tmp/violations"; bad=1; }
for df in "$tmp"/deps.*; do
    name=${df##*.}; deps=$(cut -d' ' -f2- "$df")
    [ "$deps" = "$name" ] && deps=""
    for other in $seen; do
        [ "$other" = "$name" ] && continue
        case " $deps " in *" $other "*) continue;; esac
        comm -12 "$tmp/und.$name" "$tmp/def.$other" | while read -r sym; do
            echo "layers: $name calls $sym of $other, a layer it may not use"
        done
    done
done > "$tmp/calls"
[ -s "$tmp/calls" ] && { cat "$tmp/calls"; bad=1; }
if [ "$GRAPH" = "--graph" ]; then
    for l in $seen; do echo "$l -> $(cat "$tmp/graph.$l")"; done
fi
[ "$bad" -eq 0 ] && echo "layers: $(echo $seen | wc -w) layers, includes and calls follow the layer order"
exit "$bad"
