cmake_minimum_required(VERSION 3.20)
# CXX is enabled only because Debian's Ceres::ceres is the static libceres.a,
# which must be linked by the C++ driver (docs/toolchain notes).
project(rotordyn VERSION 0.1.0 LANGUAGES C CXX)

option(RD_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# tests/fuzz: the libFuzzer harnesses of the four loaders (clang only; the
# whole build then gets coverage instrumentation and ASan+UBSan; `make fuzz`).
option(RD_FUZZ "Build the libFuzzer harnesses of tests/fuzz (clang, ASan+UBSan)" OFF)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
add_compile_options($<$<COMPILE_LANGUAGE:C>:-Wall> $<$<COMPILE_LANGUAGE:C>:-Wextra>
                    $<$<COMPILE_LANGUAGE:C>:-Wpedantic> $<$<COMPILE_LANGUAGE:C>:-Werror>)
# -Wformat-truncation (part of -Wall) guesses at every bounded snprintf, and its
# guesses change with the optimisation level and sanitizers; truncating a
# message or a label to its buffer is the intended behaviour of those calls.
if(CMAKE_C_COMPILER_ID STREQUAL "GNU")
  add_compile_options($<$<COMPILE_LANGUAGE:C>:-Wno-format-truncation>)
else()
  # clang (the fuzz build): the tables end with {NULL}, a sentinel whose other
  # fields are zero on purpose, which clang's -Wextra flags (gcc's does not).
  add_compile_options($<$<COMPILE_LANGUAGE:C>:-Wno-missing-field-initializers>)
endif()
if(RD_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(RD_FUZZ)
  if(NOT CMAKE_C_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "RD_FUZZ needs clang (CC=clang-14 CXX=clang++-14; `make fuzz` sets them)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(PkgConfig REQUIRED)
find_package(Ceres 2.1 REQUIRED)
find_package(SUNDIALS 6.4 REQUIRED COMPONENTS
             idas nvecserial sunmatrixdense sunlinsoldense sunmatrixband sunlinsolband
             sunmatrixsparse sunlinsolklu)
pkg_check_modules(YAML    REQUIRED IMPORTED_TARGET yaml-0.1)
pkg_check_modules(CHECK   REQUIRED IMPORTED_TARGET check)
pkg_check_modules(FFTW3   REQUIRED IMPORTED_TARGET fftw3)
pkg_check_modules(LAPACKE REQUIRED IMPORTED_TARGET lapacke)
pkg_check_modules(PLPLOT  REQUIRED IMPORTED_TARGET plplot)
find_package(Threads REQUIRED)
# MPI (docs/studies.md): RD_MPI=AUTO (default) builds with Open MPI when it is
# found, ON requires it, OFF leaves it out. AUTO searches again at every
# configure, so MPI installed later (`make test` installs it) is picked up;
# the Makefile re-configures a build that was made without it.
set(RD_MPI AUTO CACHE STRING "Build the MPI distribution of study points: AUTO, ON or OFF")
set_property(CACHE RD_MPI PROPERTY STRINGS AUTO ON OFF)
set(RD_MPI_ACTIVE OFF)
if(NOT RD_MPI STREQUAL "OFF")
  find_package(MPI COMPONENTS C QUIET)
  if(MPI_C_FOUND)
    set(RD_MPI_ACTIVE ON)
  elseif(RD_MPI STREQUAL "ON")
    message(FATAL_ERROR "RD_MPI=ON but no MPI for C was found (Debian: libopenmpi-dev openmpi-bin)")
  endif()
endif()
set(RD_MPI_ACTIVE ${RD_MPI_ACTIVE} CACHE INTERNAL "whether this build uses MPI")
# what an installed librotordyn.a then needs (rotordyn.pc, rotordynConfig.cmake)
if(RD_MPI_ACTIVE)
  set(RD_CONFIG_MPI "find_dependency(MPI COMPONENTS C)")
  set(RD_PC_MPI_REQUIRES " ompi-c")
else()
  set(RD_CONFIG_MPI "")
  set(RD_PC_MPI_REQUIRES "")
endif()
if(RD_MPI_ACTIVE)
  message(STATUS "rotordyn: MPI on (${MPI_C_LIBRARIES}); mpiexec: ${MPIEXEC_EXECUTABLE}")
else()
  message(STATUS "rotordyn: MPI off (RD_MPI=${RD_MPI}); studies run on one machine")
endif()
# REPORT.html: the Markdown report rendered by libcmark-gfm (a run dependency,
# .ci/deps.sh). Without it the build still works and `--report` writes
# REPORT.md only, saying why.
pkg_check_modules(CMARK_GFM IMPORTED_TARGET libcmark-gfm)
find_path(RD_CMARK_GFM_EXT_INCLUDE cmark-gfm-core-extensions.h) # libcmark-gfm-extensions-dev
if(CMARK_GFM_FOUND AND NOT RD_CMARK_GFM_EXT_INCLUDE)
  set(CMARK_GFM_FOUND FALSE)
endif()
if(NOT CMARK_GFM_FOUND)
  message(STATUS "libcmark-gfm(-extensions)-dev not found: --report writes REPORT.md only")
endif()
# Interactive charts in REPORT.html: uPlot from npm, installed by .ci/deps.sh
# into .deps/ (pinned there, never committed); RD_UPLOT_DIR overrides at run time.
set(RD_UPLOT_DIR "${CMAKE_CURRENT_SOURCE_DIR}/.deps/node_modules/uplot" CACHE PATH
    "folder of the uplot npm package (REPORT.html charts)")

# ---- the layers (docs/architecture.md) ----
# Each folder is one layer, compiled as an OBJECT library whose include path is
# a folder of symbolic links to the layers it may use (and itself) and nothing
# else: an #include "analyses/x.h" from the model layer does not compile.
# tests/test_layers (tools/check_layers.sh) checks the same rule on the
# objects' symbols, so a call that reaches up a layer fails too.
#            name      folder           may include (below it)
set(RD_LAYERS
  "models    models"
  "base      engine/base"
  "io        engine/io        base"
  "solvers   solvers          base models"
  "netlist   engine/netlist   base io models"
  "blocks    blocks           base io models netlist"
  "model     engine/model     base io models netlist solvers"
  "plot      engine/plot      base io"
  "analyses  engine/analyses  base io models netlist solvers model plot"
  "fitting   engine/fitting   base io models netlist solvers plot"
  "api       engine/api       base io models netlist solvers model plot analyses fitting blocks"
  "cli       engine/cli       base io models netlist solvers model plot analyses fitting blocks")
# Third-party libraries, each used by exactly one layer.
set(RD_DEPS_io PkgConfig::YAML)
set(RD_DEPS_sundials
  SUNDIALS::idas SUNDIALS::nvecserial SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense
  SUNDIALS::sunmatrixband SUNDIALS::sunlinsolband SUNDIALS::sunmatrixsparse SUNDIALS::sunlinsolklu)
# solvers' libraries but Ceres (the shared library links Debian's libceres.so instead)
set(RD_DEPS_solvers_common ${RD_DEPS_sundials} PkgConfig::FFTW3 PkgConfig::LAPACKE Threads::Threads)
if(RD_MPI_ACTIVE)
  list(APPEND RD_DEPS_solvers_common MPI::MPI_C)
endif()
set(RD_DEPS_solvers ${RD_DEPS_solvers_common} Ceres::ceres)
set(RD_DEPS_plot PkgConfig::PLPLOT)
if(CMARK_GFM_FOUND)
  set(RD_DEPS_analyses PkgConfig::CMARK_GFM)
endif()

set(RD_LAYER_ROOT ${CMAKE_CURRENT_BINARY_DIR}/layers)
set(RD_LIB_LAYERS "")
set(RD_LAYER_TABLE "")
foreach(entry ${RD_LAYERS})
  string(REGEX REPLACE " +" ";" entry "${entry}")
  list(GET entry 0 name)
  list(GET entry 1 dir)
  set(RD_DIR_${name} ${CMAKE_CURRENT_SOURCE_DIR}/${dir})
endforeach()
foreach(entry ${RD_LAYERS})
  string(REGEX REPLACE " +" ";" entry "${entry}")
  list(POP_FRONT entry name dir)
  # the layer's include folder: links to itself and to the layers it may use
  set(inc ${RD_LAYER_ROOT}/${name})
  # made anew at each configure, so a layer that loses a use loses its link too
  file(GLOB old_links ${inc}/*)
  if(old_links)
    file(REMOVE ${old_links})
  endif()
  file(MAKE_DIRECTORY ${inc})
  foreach(dep ${name} ${entry})
    if(NOT EXISTS ${inc}/${dep})
      file(CREATE_LINK ${RD_DIR_${dep}} ${inc}/${dep} SYMBOLIC)
    endif()
  endforeach()
  # the include folder of tests, benches and tools: every layer
  if(NOT EXISTS ${RD_LAYER_ROOT}/all/${name})
    file(MAKE_DIRECTORY ${RD_LAYER_ROOT}/all)
    file(CREATE_LINK ${RD_DIR_${name}} ${RD_LAYER_ROOT}/all/${name} SYMBOLIC)
  endif()
  file(GLOB src CONFIGURE_DEPENDS ${RD_DIR_${name}}/*.c)
  list(REMOVE_ITEM src ${RD_DIR_cli}/main.c)
  add_library(rd_${name} OBJECT ${src})
  set_target_properties(rd_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_include_directories(rd_${name} PRIVATE ${inc})
  target_compile_definitions(rd_${name} PRIVATE RD_VERSION="${PROJECT_VERSION}")
  if(RD_MPI_ACTIVE AND name STREQUAL "solvers")
    target_compile_definitions(rd_${name} PRIVATE RD_HAVE_MPI=1)
  endif()
  if(name STREQUAL "analyses")
    target_compile_definitions(rd_${name} PRIVATE RD_UPLOT_DIR="${RD_UPLOT_DIR}"
                               $<$<BOOL:${CMARK_GFM_FOUND}>:RD_HAVE_CMARK_GFM>)
  endif()
  foreach(dep ${name} ${entry})
    if(RD_DEPS_${dep} AND dep STREQUAL name)
      target_link_libraries(rd_${name} PRIVATE ${RD_DEPS_${dep}})
    endif()
  endforeach()
  if(NOT name STREQUAL "cli")
    list(APPEND RD_LIB_LAYERS ${name})
  endif()
  string(REPLACE ";" " " deps "${entry}")
  string(APPEND RD_LAYER_TABLE "${name} ${dir} | ${deps} | $<JOIN:$<TARGET_OBJECTS:rd_${name}>, >\n")
endforeach()
# For tests/test_layers: per layer its folder, the layers it may use, its objects.
file(GENERATE OUTPUT ${RD_LAYER_ROOT}/layers.txt CONTENT "${RD_LAYER_TABLE}")

# librotordyn.a: every layer but the CLI.
set(RD_LIB_OBJECTS "")
foreach(name ${RD_LIB_LAYERS})
  list(APPEND RD_LIB_OBJECTS $<TARGET_OBJECTS:rd_${name}>)
endforeach()
add_library(rotordyn_lib STATIC ${RD_LIB_OBJECTS})
set_target_properties(rotordyn_lib PROPERTIES OUTPUT_NAME rotordyn POSITION_INDEPENDENT_CODE ON)
target_include_directories(rotordyn_lib PUBLIC
  $<BUILD_INTERFACE:${RD_LAYER_ROOT}/all>
  $<INSTALL_INTERFACE:include> $<INSTALL_INTERFACE:include/rotordyn>)
target_compile_definitions(rotordyn_lib PUBLIC RD_VERSION="${PROJECT_VERSION}")
target_link_libraries(rotordyn_lib PUBLIC
  ${RD_DEPS_io} ${RD_DEPS_solvers} ${RD_DEPS_plot} ${RD_DEPS_analyses} m)

# librotordyn.so: the same objects as a shared library for embedding (the C
# API of engine/api/rd_api.h, the Python package python/rotordyn). Only the
# rd_* symbols are exported (cmake/rotordyn.map); its SONAME carries major and
# minor version while the version is 0.x. Ceres comes in as Debian's shared
# libceres.so (its CMake target is the static archive). Not built under
# RD_SANITIZE: an instrumented .so cannot be loaded by an uninstrumented host
# such as python3 without LD_PRELOAD of the sanitizer runtime.
if(NOT RD_SANITIZE)
  find_library(RD_CERES_SHARED NAMES libceres.so.3 libceres.so REQUIRED)
  add_library(rotordyn_shared SHARED ${RD_LIB_OBJECTS})
  set_target_properties(rotordyn_shared PROPERTIES OUTPUT_NAME rotordyn
    VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
    LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmake/rotordyn.map)
  target_link_options(rotordyn_shared PRIVATE
    -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/cmake/rotordyn.map -Wl,--no-undefined)
  target_include_directories(rotordyn_shared PUBLIC
    $<BUILD_INTERFACE:${RD_LAYER_ROOT}/all>
    $<INSTALL_INTERFACE:include> $<INSTALL_INTERFACE:include/rotordyn>)
  target_compile_definitions(rotordyn_shared PUBLIC RD_VERSION="${PROJECT_VERSION}")
  target_link_libraries(rotordyn_shared PRIVATE
    ${RD_DEPS_io} ${RD_DEPS_solvers_common} ${RD_DEPS_plot} ${RD_DEPS_analyses} ${RD_CERES_SHARED} m)
endif()

# The CLI layer as a library of its own (the binary, the man page generator).
add_library(rotordyn_cli STATIC $<TARGET_OBJECTS:rd_cli>)
target_link_libraries(rotordyn_cli PUBLIC rotordyn_lib)
add_executable(rotordyn engine/cli/main.c)
target_include_directories(rotordyn PRIVATE ${RD_LAYER_ROOT}/cli)
target_link_libraries(rotordyn PRIVATE rotordyn_cli)

enable_testing()
add_subdirectory(tests)
add_subdirectory(bench)
if(RD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

include(GNUInstallDirs)
# The man page rotordyn(1), generated from the table of commands (engine/cli/commands.c, tools/gen_man.c).
add_executable(rotordyn_gen_man tools/gen_man.c)
target_link_libraries(rotordyn_gen_man PRIVATE rotordyn_cli)
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/rotordyn.1
                   COMMAND rotordyn_gen_man ${CMAKE_CURRENT_BINARY_DIR}/rotordyn.1
                   DEPENDS rotordyn_gen_man
                   COMMENT "Generating the man page rotordyn.1" VERBATIM)
add_custom_target(rotordyn_man ALL DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/rotordyn.1)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/rotordyn.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
set(RD_INSTALL_TARGETS rotordyn rotordyn_lib)
if(TARGET rotordyn_shared)
  list(APPEND RD_INSTALL_TARGETS rotordyn_shared)
endif()
install(TARGETS ${RD_INSTALL_TARGETS} EXPORT rotordynTargets
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
# The public headers: the API of librotordyn.a (docs/architecture.md). They are
# installed under include/rotordyn/<layer>/, so a program writes
# #include <rotordyn/model/model.h>; the headers' own includes ("base/diag.h")
# resolve through include/rotordyn, which rotordyn.pc and the CMake package add.
# *_impl.h and *_internal.h headers stay private. tests/install checks that an
# installed tree builds and runs a small program, and that every public header
# compiles on its own (so this list is closed under #include).
set(RD_PUBLIC_HEADERS
  engine/base/rd_status.h engine/base/diag.h engine/base/units.h engine/base/progress.h
  engine/io/node.h
  engine/netlist/netlist.h engine/netlist/block.h engine/netlist/fluid_file.h
  engine/model/model.h engine/model/signals.h engine/model/linearise.h engine/model/rotor_sim.h
  engine/model/static_eq.h engine/model/solver_auto.h
  engine/analyses/analysis.h
  engine/plot/plot.h
  engine/api/rd_api.h
  blocks/blocks.h
  solvers/mpi_ranks.h solvers/dae.h solvers/ida_driver.h solvers/modal.h solvers/spectrum.h solvers/motion_class.h solvers/fit.h
  models/mr_fluid.h models/mrd_film.h models/timoshenko.h models/hertz_ball.h)
foreach(h ${RD_PUBLIC_HEADERS})
  get_filename_component(layer_dir ${h} DIRECTORY)
  get_filename_component(layer ${layer_dir} NAME)
  install(FILES ${h} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/rotordyn/${layer})
endforeach()
string(REPLACE ";" " " RD_PUBLIC_HEADER_LIST "${RD_PUBLIC_HEADERS}")
# rotordyn.pc is relocatable: its prefix is found from the file's own folder.
set(RD_PC_PREFIX "\${pcfiledir}/..")
string(REPLACE "/" ";" libdir_parts "${CMAKE_INSTALL_LIBDIR}")
foreach(part ${libdir_parts})
  string(APPEND RD_PC_PREFIX "/..")
endforeach()
set(RD_PC_CMARK "")
if(CMARK_GFM_FOUND)
  set(RD_PC_CMARK " libcmark-gfm")
endif()
configure_file(cmake/rotordyn.pc.in ${CMAKE_CURRENT_BINARY_DIR}/rotordyn.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/rotordyn.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
install(EXPORT rotordynTargets NAMESPACE rotordyn:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rotordyn)
configure_file(cmake/rotordynConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/rotordynConfig.cmake @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/rotordynConfig.cmake DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rotordyn)

# The Python package (python/rotordyn, docs/embedding.md) where Debian's python3
# finds it under the install prefix (cmake/install_python.cmake).
if(TARGET rotordyn_shared)
  set(RD_PYTHON /usr/bin/python3 CACHE FILEPATH "the python3 the package is installed for")
  set(RD_PYTHON_DIR "" CACHE STRING
      "install folder of the Python package, relative to the prefix (empty: Debian's dist-packages)")
  execute_process(COMMAND ${RD_PYTHON} -c "import sys; print('%d.%d' % sys.version_info[:2])"
                  OUTPUT_VARIABLE RD_PY_VER OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(NOT RD_PY_VER)
    set(RD_PY_VER 3)
  endif()
  set(RD_SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
  install(CODE "set(RD_PY_SRC \"${CMAKE_CURRENT_SOURCE_DIR}/python/rotordyn\")
set(RD_PY_VER \"${RD_PY_VER}\")
set(RD_PY_DIR \"${RD_PYTHON_DIR}\")
set(RD_PY_LIB \"${CMAKE_INSTALL_LIBDIR}/librotordyn.so.${RD_SOVERSION}\")")
  install(SCRIPT cmake/install_python.cmake)
endif()
