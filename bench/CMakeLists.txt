# Benchmarks: bench/bench_*.c are built but not run by ctest; bench/run prints figures.
file(GLOB RD_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.c)
list(REMOVE_ITEM RD_BENCH_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/bench_util.c)
# bench_util: the clock and the peak probe every benchmark shares.
add_library(rd_bench_util STATIC bench_util.c)
target_link_libraries(rd_bench_util PUBLIC rotordyn_lib)
foreach(src ${RD_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE rd_bench_util rotordyn_lib)
  target_compile_definitions(${name} PRIVATE RD_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             RD_BINARY_DIR="${PROJECT_BINARY_DIR}")
endforeach()
# bench_study launches `mpiexec -n 2 rotordyn run ...` when the build has MPI.
if(RD_MPI_ACTIVE AND MPIEXEC_EXECUTABLE)
  target_compile_definitions(bench_study PRIVATE RD_MPIEXEC="${MPIEXEC_EXECUTABLE}")
else()
  target_compile_definitions(bench_study PRIVATE RD_MPIEXEC="")
endif()
