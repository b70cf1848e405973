#!/bin/sh
# run.sh SOURCE_DIR BUILD_DIR - the installed package works for a program of
# one's own: `cmake --install` into a scratch prefix, then
#  1. every installed header compiles on its own (the public set is closed
#     under #include and needs no private header),
#  2. tests/install/demo.c builds with `pkg-config --cflags --libs --static
#     rotordyn` and runs the Jeffcott example,
#  3. the same program builds through the CMake package (find_package).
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
(cd "$SRC" && "$W/demo_pc" examples/linear/jeffcott.yaml "$W/out_pc") > "$W/demo_pc.log"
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
