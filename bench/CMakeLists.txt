# Benchmarks: bench/bench_*.c are built but not run by ctest; bench/run prints figures.
file(GLOB RD_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.c)
foreach(src ${RD_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE rotordyn_lib)
  target_compile_definitions(${name} PRIVATE RD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
