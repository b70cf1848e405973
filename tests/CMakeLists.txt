# Every tests/test_*.c is one Check runner (its own main) and one CTest test.
# Check's per-test timeout is raised through CK_DEFAULT_TIMEOUT / CK_TIMEOUT_MULTIPLIER
# so that the sanitizer build (5-10x slower) does not time out.
file(GLOB RD_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.c)
if(RD_SANITIZE)
  set(RD_CK_MULT 10)
else()
  set(RD_CK_MULT 1)
endif()
# tests/support: the helpers the runners share (rd_test.h), one copy each.
add_library(rd_test_support STATIC support/rd_test.c support/rd_test_block.c support/rd_test_plot.c)
target_include_directories(rd_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(rd_test_support PRIVATE RD_BINARY_DIR="${PROJECT_BINARY_DIR}")
target_link_libraries(rd_test_support PUBLIC rotordyn_cli PkgConfig::CHECK)
foreach(src ${RD_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE rd_test_support rotordyn_cli PkgConfig::CHECK)
  target_compile_definitions(${name} PRIVATE
    RD_SOURCE_DIR="${PROJECT_SOURCE_DIR}" RD_BINARY_DIR="${PROJECT_BINARY_DIR}")
  add_dependencies(${name} rotordyn) # test_cli, test_examples spawn the binary
  add_test(NAME ${name} COMMAND ${name} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(${name} PROPERTIES
    ENVIRONMENT "CK_DEFAULT_TIMEOUT=60;CK_TIMEOUT_MULTIPLIER=${RD_CK_MULT};LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/.ci/lsan.supp"
    TIMEOUT 3000)
endforeach()
# The layer rule (docs/architecture.md): includes and calls go only down.
add_test(NAME test_layers
         COMMAND sh ${PROJECT_SOURCE_DIR}/tools/check_layers.sh ${PROJECT_BINARY_DIR}/layers/layers.txt)
# The installed package builds and runs a program of one's own (tests/install/run.sh).
add_test(NAME test_install
         COMMAND sh ${PROJECT_SOURCE_DIR}/tests/install/run.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
set(RD_INSTALL_ENV "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/.ci/lsan.supp")
if(RD_SANITIZE)
  list(APPEND RD_INSTALL_ENV "RD_INSTALL_FLAGS=-fsanitize=address,undefined")
endif()
set_tests_properties(test_install PROPERTIES TIMEOUT 600 ENVIRONMENT "${RD_INSTALL_ENV}")
# test_study runs `mpiexec -n 3 rotordyn run ...` when the build has MPI.
if(RD_MPI_ACTIVE AND MPIEXEC_EXECUTABLE)
  target_compile_definitions(test_study PRIVATE RD_MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()
# REPORT.html in headless Chromium (tests/report/browser.sh; skipped without chromium).
add_test(NAME test_report_browser
         COMMAND sh ${PROJECT_SOURCE_DIR}/tests/report/browser.sh $<TARGET_FILE:rotordyn>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/report_browser)
set_tests_properties(test_report_browser PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600
                     ENVIRONMENT "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/.ci/lsan.supp")
# The Python package over librotordyn.so (tests/python/run.sh; skipped, exit 77,
# when Debian's python3 lacks numpy or pytest; not in the sanitizer build,
# which has no librotordyn.so).
if(TARGET rotordyn_shared)
  add_test(NAME test_python
           COMMAND sh ${PROJECT_SOURCE_DIR}/tests/python/run.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
  set_tests_properties(test_python PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77)
endif()
# The paper-rotor acceptance test of issue 13 (about 90 s CPU): label `paper`, left out of
# `make sanitize` (ctest -LE paper there; docs/testing.md).
set_tests_properties(test_paper_continuation PROPERTIES LABELS paper)
