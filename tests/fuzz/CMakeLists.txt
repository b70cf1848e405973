# libFuzzer harnesses (RD_FUZZ=ON, clang): one executable per loader, linked
# with -fsanitize=fuzzer; tests/fuzz/run.sh runs them (`make fuzz`, .ci/run).
set(RD_FUZZ_TARGETS fuzz_netlist fuzz_fluid fuzz_fit_spec fuzz_csv)
add_library(rd_fuzz_util STATIC fuzz_util.c)
target_compile_definitions(rd_fuzz_util PRIVATE RD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
foreach(name ${RD_FUZZ_TARGETS})
  add_executable(${name} ${name}.c)
  target_link_libraries(${name} PRIVATE rd_fuzz_util rotordyn_lib)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endforeach()
add_custom_target(fuzz_all DEPENDS ${RD_FUZZ_TARGETS})
