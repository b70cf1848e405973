#!/bin/sh
# run.sh SOURCE_DIR BUILD_DIR - the installed package works for a program of
# one's own: `cmake --install` into a scratch prefix, then
#  1. every installed header compiles on its own (the public set is closed
#     under #include and needs no private header),
#  2. tests/install/demo.c builds with `pkg-config --cflags --libs --static
#     rotordyn` and runs the Jeffcott example,
#  3. the same program builds through the CMake package (find_package);
#  with librotordyn.so installed (every build but the sanitizer one):
#  4. it exports only rd_* / RD_* symbols and has the SONAME librotordyn.so.0.1;
#  5. tests/install/embed.c, over the embedding API alone, builds with the C
#     compiler and `pkg-config --libs rotordyn` (no private libraries) and
#     through the CMake package's rotordyn::rotordyn_shared, and runs;
#  6. Debian's /usr/bin/python3 imports the installed Python package from the
#     prefix's dist-packages without any variable set (it finds the library
#     through _config.py), and `pip install --no-build-isolation` of python/
#     into a `venv --system-site-packages` works (skipped without numpy/venv).
# RD_INSTALL_FLAGS: extra compile and link flags (the sanitizer build's
# -fsanitize=..., without which its instrumented library does not link).
set -eu
SRC=$1; BUILD=$2; XF=${RD_INSTALL_FLAGS:-}
W=$BUILD/tests/install_tmp; rm -rf "$W"; mkdir -p "$W"
cmake --install "$BUILD" --prefix "$W/prefix" > "$W/install.log"
PC=$(dirname "$(find "$W/prefix" -name rotordyn.pc)")
export PKG_CONFIG_PATH="$PC"
CFLAGS=$(pkg-config --cflags rotordyn)
n=0
for h in $(cd "$W/prefix/include" && find rotordyn -name '*.h' | sort); do
    case "$h" in *_impl.h|*_internal.h) echo "private header installed: $h"; exit 1;; esac
    printf '#include <%s>\nint main(void) { return 0; }\n' "$h" > "$W/one.c"
    # shellcheck disable=SC2086
    cc -std=c11 -Wall -Wextra -Wpedantic -Werror $XF $CFLAGS -fsyntax-only "$W/one.c" ||
        { echo "installed header does not compile on its own: $h"; exit 1; }
    n=$((n + 1))
done
echo "headers: $n compile on their own"
# shellcheck disable=SC2046
c++ -x c -std=c11 -Wall -Wextra -Werror $XF $CFLAGS "$SRC/tests/install/demo.c" -x none \
    $XF $(pkg-config --libs --static rotordyn) -o "$W/demo_pc"
LIBDIR=$(pkg-config --variable=libdir rotordyn)
# with librotordyn.so installed the linker takes it for -lrotordyn
(cd "$SRC" && LD_LIBRARY_PATH="$LIBDIR" "$W/demo_pc" examples/linear/jeffcott.yaml "$W/out_pc") \
    > "$W/demo_pc.log"
grep -q '^dofs ' "$W/demo_pc.log"
test -s "$W/out_pc/summary.json"
echo "pkg-config: $(cat "$W/demo_pc.log")"
mkdir -p "$W/cmake_proj"
cat > "$W/cmake_proj/CMakeLists.txt" <<CM
cmake_minimum_required(VERSION 3.20)
project(demo LANGUAGES C CXX)
find_package(rotordyn REQUIRED)
add_executable(demo $SRC/tests/install/demo.c)
target_link_libraries(demo PRIVATE rotordyn::rotordyn_lib)
CM
cmake -S "$W/cmake_proj" -B "$W/cmake_build" -DCMAKE_PREFIX_PATH="$W/prefix" \
    -DCMAKE_C_FLAGS="$XF" -DCMAKE_EXE_LINKER_FLAGS="$XF" > "$W/cmake.log" 2>&1 ||
    { cat "$W/cmake.log"; exit 1; }
cmake --build "$W/cmake_build" > "$W/cmake_build.log" 2>&1 || { cat "$W/cmake_build.log"; exit 1; }
(cd "$SRC" && "$W/cmake_build/demo" examples/linear/jeffcott.yaml "$W/out_cmake") > "$W/demo_cmake.log"
cmp "$W/demo_pc.log" "$W/demo_cmake.log"
echo "cmake package: $(cat "$W/demo_cmake.log")"

SO=$(find "$W/prefix" -name 'librotordyn.so' | head -n 1)
if [ -z "$SO" ]; then
    echo "librotordyn.so: not built (RD_SANITIZE): shared-library checks skipped"
    exit 0
fi
bad=$(nm -D --defined-only "$SO" | awk '{print $3}' | grep -v -E '^(rd_|RD_)' || true)
[ -z "$bad" ] || { echo "librotordyn.so exports symbols without rd_: $bad"; exit 1; }
objdump -p "$SO" | grep -q 'SONAME *librotordyn.so.0.1$' || { echo "bad SONAME"; exit 1; }
echo "librotordyn.so: $(nm -D --defined-only "$SO" | wc -l) symbols, all rd_*"
# shellcheck disable=SC2046
cc -std=c11 -Wall -Wextra -Wpedantic -Werror $(pkg-config --cflags rotordyn) \
    "$SRC/tests/install/embed.c" $(pkg-config --libs rotordyn) -o "$W/embed_pc"
(cd "$SRC" && LD_LIBRARY_PATH="$LIBDIR" "$W/embed_pc" examples/linear/jeffcott.yaml steady) \
    > "$W/embed_pc.log"
grep -q '^transient steady: ok, table ' "$W/embed_pc.log"
grep -q '^error at bad.yaml:3:' "$W/embed_pc.log"
echo "embedding API (pkg-config, shared): $(head -n 2 "$W/embed_pc.log" | tail -n 1)"
mkdir -p "$W/cmake_embed"
cat > "$W/cmake_embed/CMakeLists.txt" <<CM
cmake_minimum_required(VERSION 3.20)
project(embed LANGUAGES C)
find_package(rotordyn REQUIRED)
add_executable(embed $SRC/tests/install/embed.c)
target_link_libraries(embed PRIVATE rotordyn::rotordyn_shared)
CM
cmake -S "$W/cmake_embed" -B "$W/cmake_embed_build" -DCMAKE_PREFIX_PATH="$W/prefix" \
    > "$W/cmake_embed.log" 2>&1 || { cat "$W/cmake_embed.log"; exit 1; }
cmake --build "$W/cmake_embed_build" > "$W/cmake_embed_build.log" 2>&1 ||
    { cat "$W/cmake_embed_build.log"; exit 1; }
(cd "$SRC" && "$W/cmake_embed_build/embed" examples/linear/jeffcott.yaml steady) > "$W/embed_cmake.log"
cmp "$W/embed_pc.log" "$W/embed_cmake.log"
echo "embedding API (CMake package, shared): same output"
PY=/usr/bin/python3
if ! "$PY" -c 'import numpy, venv, ensurepip' 2>/dev/null; then
    echo "python: $PY lacks numpy or venv: package checks skipped"
    exit 0
fi
SITE=$(find "$W/prefix" -path '*dist-packages/rotordyn/__init__.py' | head -n 1)
[ -n "$SITE" ] || { echo "the Python package is not installed under dist-packages"; exit 1; }
SITE=$(dirname "$(dirname "$SITE")")
PYCHECK='import rotordyn as rd, sys
m = rd.load("examples/linear/jeffcott.yaml")
r = m.run("{name: c, type: modal, speeds: [0], modes: 2}")
print(rd.__version__, rd._lib.lib._name, len(r.table["frequency"]))'
(cd "$SRC" && env -u ROTORDYN_LIBRARY -u ROTORDYN_BUILD PYTHONPATH="$SITE" \
    PYTHONDONTWRITEBYTECODE=1 "$PY" -c "$PYCHECK") > "$W/py_site.log"
grep -q "$W/prefix/.*librotordyn.so.0.1 2\$" "$W/py_site.log" ||
    { cat "$W/py_site.log"; echo "installed package did not load the installed library"; exit 1; }
echo "python (installed, ${SITE#"$W"/prefix/}): $(cat "$W/py_site.log")"
rm -rf "$W/pysrc" && cp -r "$SRC/python" "$W/pysrc" && rm -rf "$W/pysrc/rotordyn/__pycache__"
"$PY" -m venv --system-site-packages "$W/venv"
"$W/venv/bin/pip" install -q --no-build-isolation --no-index "$W/pysrc" > "$W/pip.log" 2>&1 ||
    { cat "$W/pip.log"; exit 1; }
(cd "$SRC" && env -u ROTORDYN_BUILD ROTORDYN_LIBRARY="$SO" PYTHONDONTWRITEBYTECODE=1 \
    "$W/venv/bin/python" -c "$PYCHECK") > "$W/py_venv.log"
(cd / && ROTORDYN_LIBRARY="$SO" "$W/venv/bin/python" -c 'import rotordyn; print(rotordyn.__file__)') \
    | grep -q "^$W/venv/lib/python3.*/site-packages/rotordyn/__init__.py$" ||
    { echo "the venv does not import its own copy of the package"; exit 1; }
echo "python (venv + pip --no-build-isolation): $(cat "$W/py_venv.log")"
