cmake_minimum_required(VERSION 3.20)
# CXX is enabled only because Debian's Ceres::ceres is the static libceres.a,
# which must be linked by the C++ driver (docs/toolchain notes).
project(rotordyn VERSION 0.1.0 LANGUAGES C CXX)

option(RD_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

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
add_compile_options($<$<COMPILE_LANGUAGE:C>:-Wno-format-truncation>)
if(RD_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(PkgConfig REQUIRED)
find_package(Ceres 2.1 REQUIRED)
find_package(SUNDIALS 6.4 REQUIRED COMPONENTS
             ida nvecserial sunmatrixdense sunlinsoldense sunmatrixband sunlinsolband
             sunmatrixsparse sunlinsolklu)
pkg_check_modules(YAML    REQUIRED IMPORTED_TARGET yaml-0.1)
pkg_check_modules(CHECK   REQUIRED IMPORTED_TARGET check)
pkg_check_modules(FFTW3   REQUIRED IMPORTED_TARGET fftw3)
pkg_check_modules(LAPACKE REQUIRED IMPORTED_TARGET lapacke)
pkg_check_modules(PLPLOT  REQUIRED IMPORTED_TARGET plplot)
find_package(Threads REQUIRED)

# One library holds the engine, the blocks, the pure models and the solvers.
file(GLOB RD_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/engine/*.c ${CMAKE_CURRENT_SOURCE_DIR}/blocks/*.c
     ${CMAKE_CURRENT_SOURCE_DIR}/models/*.c ${CMAKE_CURRENT_SOURCE_DIR}/solvers/*.c)
list(REMOVE_ITEM RD_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/engine/main.c)
add_library(rotordyn_lib STATIC ${RD_SOURCES})
set_target_properties(rotordyn_lib PROPERTIES OUTPUT_NAME rotordyn POSITION_INDEPENDENT_CODE ON)
target_include_directories(rotordyn_lib PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/engine>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/models>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/blocks>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/solvers>
  $<INSTALL_INTERFACE:include/rotordyn>)
target_compile_definitions(rotordyn_lib PUBLIC RD_VERSION="${PROJECT_VERSION}")
target_link_libraries(rotordyn_lib PUBLIC
  SUNDIALS::ida SUNDIALS::nvecserial SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense
  SUNDIALS::sunmatrixband SUNDIALS::sunlinsolband SUNDIALS::sunmatrixsparse SUNDIALS::sunlinsolklu
  PkgConfig::YAML PkgConfig::FFTW3 PkgConfig::LAPACKE PkgConfig::PLPLOT Ceres::ceres
  Threads::Threads m)

add_executable(rotordyn engine/main.c)
target_link_libraries(rotordyn PRIVATE rotordyn_lib)

enable_testing()
add_subdirectory(tests)
add_subdirectory(bench)

include(GNUInstallDirs)
# The man page rotordyn(1), generated from the --help texts (engine/cli_help.c, tools/gen_man.c).
add_executable(rotordyn_gen_man tools/gen_man.c)
target_link_libraries(rotordyn_gen_man PRIVATE rotordyn_lib)
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/rotordyn.1
                   COMMAND rotordyn_gen_man ${CMAKE_CURRENT_BINARY_DIR}/rotordyn.1
                   DEPENDS rotordyn_gen_man
                   COMMENT "Generating the man page rotordyn.1" VERBATIM)
add_custom_target(rotordyn_man ALL DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/rotordyn.1)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/rotordyn.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
install(TARGETS rotordyn rotordyn_lib EXPORT rotordynTargets
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
file(GLOB RD_HEADERS engine/*.h models/*.h blocks/*.h solvers/*.h)
install(FILES ${RD_HEADERS} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/rotordyn)
configure_file(cmake/rotordyn.pc.in ${CMAKE_CURRENT_BINARY_DIR}/rotordyn.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/rotordyn.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
install(EXPORT rotordynTargets NAMESPACE rotordyn:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rotordyn)
install(FILES cmake/rotordynConfig.cmake DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rotordyn)
