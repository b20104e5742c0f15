find_package(GTest REQUIRED)
include(GoogleTest)

# cbtreq_add_gtests(TARGET LABEL TIMEOUT): ctest runs each test of TARGET in a process of its
# own, or, with -DCBTREQ_CTEST_BY_SUITE=ON (the asan and tsan presets), each suite: a
# sanitizer's start-up and exit take about half a second a process, which per test was a third
# of those stages. The suites are read from the sources' TEST( and TEST_F( lines, and the test
# LABEL.suites checks that they are every suite the binary lists.
option(CBTREQ_CTEST_BY_SUITE "Register one ctest test per GoogleTest suite instead of per test" OFF)
function(cbtreq_add_gtests target label timeout)
  if(NOT CBTREQ_CTEST_BY_SUITE)
    gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${timeout} LABELS ${label})
    return()
  endif()
  get_target_property(sources ${target} SOURCES)
  set(suites)
  foreach(source ${sources})
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${source})
    file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/${source} lines REGEX "^TEST(_F)?\\([A-Za-z0-9_]+,")
    foreach(line ${lines})
      string(REGEX REPLACE "^TEST(_F)?\\(([A-Za-z0-9_]+),.*" "\\2" suite "${line}")
      list(APPEND suites ${suite})
    endforeach()
  endforeach()
  list(REMOVE_DUPLICATES suites)
  list(SORT suites)
  foreach(suite ${suites})
    add_test(NAME ${label}.${suite} COMMAND ${target} --gtest_filter=${suite}.*)
    set_tests_properties(${label}.${suite} PROPERTIES TIMEOUT 1200 LABELS ${label})
  endforeach()
  string(JOIN " " expected ${suites})
  add_test(NAME ${label}.suites COMMAND sh -c
    "listed=$($<TARGET_FILE:${target}> --gtest_list_tests | sed -n 's/^\\([A-Za-z0-9_]*\\)\\.$/\\1/p' | LC_ALL=C sort | tr '\\n' ' '); \
     [ \"$listed\" = \"${expected} \" ] || { echo \"the binary lists: $listed\"; echo \"registered: ${expected}\"; exit 1; }")
  set_tests_properties(${label}.suites PROPERTIES LABELS ${label})
endfunction()

# The folders mirror the code's: tests/core/<stage>/<unit>_test.cpp tests core/<stage>/<unit>.cpp;
# tests/core/ itself holds the suites across stages (hand-worked trees through solve(), seeded
# random trees against brute force, budgets); tests/readme_test.cpp the documents' samples.
# Two binaries, by label: `unit` (core/ and api/: `ctest -L unit` is the quick loop) and
# `service` (server/ and the documents: sockets, subprocesses, the cbtreq binary).
set(CBTREQ_TEST_LIBS cbtserver cbtbench cbtreq_warnings GTest::gtest_main PkgConfig::PUGIXML ZLIB::ZLIB)
# Under ThreadSanitizer (-DCBTREQ_TSAN=ON) the unit binary holds only the suites that start
# threads: core/ is single-threaded but for the Watchdog that interrupts a solve at its deadline
# (deadline, budget), so the other suites, and the slow one, would show no race however long
# they ran; the service tests, where requests meet on threads, all run.
set(CBTREQ_UNIT_TEST_SOURCES
  core/model/validate_test.cpp core/model/assumption_test.cpp core/model/deadline_test.cpp
  core/semantics/schedule_test.cpp core/semantics/tick_test.cpp core/semantics/ternary_tick_test.cpp
  core/encode/encoding_test.cpp core/encode/execution_test.cpp core/encode/smtlib_test.cpp
  core/summaries/word_buffer_test.cpp core/summaries/pair_set_test.cpp core/summaries/pair_algebra_test.cpp
  core/summaries/liveness_test.cpp core/summaries/plans_summary_test.cpp core/summaries/plans_walk_test.cpp
  core/summaries/execution_summary_test.cpp core/summaries/execution_walk_test.cpp core/summaries/summarize_test.cpp
  core/engines/enumerate_test.cpp core/engines/circuit_sat_test.cpp core/engines/allsat_plans_test.cpp core/engines/allsat_execution_test.cpp
  core/engines/qe_test.cpp
  core/minimize/cube_matrix_test.cpp core/minimize/columns_test.cpp core/minimize/tautology_test.cpp
  core/minimize/minimize_test.cpp core/minimize/expand_test.cpp core/minimize/irredundant_test.cpp
  core/minimize/formula_test.cpp
  core/explain/plan_witness_test.cpp core/explain/state_check_test.cpp core/explain/nearest_fixes_test.cpp core/explain/failure_reasons_test.cpp core/explain/diagnose_test.cpp
  core/explain/compare_test.cpp
  core/encode/answer_circuit_test.cpp core/solve_test.cpp core/random_test.cpp core/budget_test.cpp core/outcomes_test.cpp
  api/btcpp_xml_test.cpp api/btcpp_models_test.cpp api/btcpp_skeleton_test.cpp api/btcpp_script_test.cpp api/btcpp_export_test.cpp api/json_events_test.cpp api/lint_report_test.cpp api/option_table_test.cpp api/real_trees_test.cpp api/render_test.cpp api/request_test.cpp api/warnings_test.cpp api/document_writer_test.cpp)
if(CBTREQ_TSAN)
  set(CBTREQ_UNIT_TEST_SOURCES core/model/deadline_test.cpp core/budget_test.cpp)
endif()
add_executable(cbtreq_unit_tests ${CBTREQ_UNIT_TEST_SOURCES})
target_link_libraries(cbtreq_unit_tests PRIVATE ${CBTREQ_TEST_LIBS})
# The public trees real_trees_test reads (tools/test points it at ../shared/conformance/).
set(CBTREQ_REAL_TREES "" CACHE PATH "../shared/conformance/real-trees: BehaviorTree.CPP files for real_trees_test")
target_compile_definitions(cbtreq_unit_tests PRIVATE
  CBTREQ_BIN="$<TARGET_FILE:cbtreq>" CBTREQ_SOURCE_DIR="${CMAKE_SOURCE_DIR}"  # render_test runs the binary
  CBTREQ_REAL_TREES="${CBTREQ_REAL_TREES}")
add_dependencies(cbtreq_unit_tests cbtreq)
cbtreq_add_gtests(cbtreq_unit_tests unit 300)

add_executable(cbtreq_tests
  server/admission_test.cpp server/cache_test.cpp server/cli_test.cpp server/framing_test.cpp
  server/httplib_test.cpp server/server_test.cpp server/subprocess_test.cpp server/hostile_test.cpp
  server/page_test.cpp server/progress_line_test.cpp
  readme_test.cpp)
target_link_libraries(cbtreq_tests PRIVATE ${CBTREQ_TEST_LIBS})
target_compile_definitions(cbtreq_tests PRIVATE
  CBTREQ_BIN="$<TARGET_FILE:cbtreq>" CBTREQ_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(cbtreq_tests cbtreq)
cbtreq_add_gtests(cbtreq_tests service 300)

# The slow suite: `ctest -L slow` runs only it, `ctest -LE slow` everything else.
if(NOT CBTREQ_TSAN)
  add_executable(cbtreq_slow_tests slow_test.cpp)
  target_link_libraries(cbtreq_slow_tests PRIVATE cbtserver cbtbench cbtreq_warnings GTest::gtest_main)
  target_compile_definitions(cbtreq_slow_tests PRIVATE CBTREQ_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  cbtreq_add_gtests(cbtreq_slow_tests slow 1200)
endif()

# The conformance suite against BehaviorTree.CPP itself, when -DCBTREQ_BTCPP_SOURCE names its
# source (tools/test points it at ../shared/conformance/); release builds only.
if(NOT CBTREQ_TSAN AND NOT CBTREQ_SANITIZE)
  add_subdirectory(conformance)
endif()

# Tests with tools from outside the build: the playground in headless Chromium
# (tests/browser/playground.cjs, screenshots under screenshots/), where the page was built and
# Debian's chromium is found; `cbtreq render --format dot` of every example read by Graphviz's
# dot; the page's modules under Node's test runner. -DCBTREQ_TOOL_TESTS=ON (tools/test) makes
# the tools a requirement, so CI never skips them.
option(CBTREQ_TOOL_TESTS "Require the tests that need chromium, Node.js and Graphviz's dot" OFF)
find_program(CBTREQ_CHROMIUM chromium)
find_program(CBTREQ_DOT dot)
if(CBTREQ_PLAYGROUND AND CBTREQ_CHROMIUM)
  add_test(NAME browser.playground
    COMMAND ${CBTREQ_NODE} ${CMAKE_SOURCE_DIR}/tests/browser/playground.cjs $<TARGET_FILE:cbtreq> ${CMAKE_BINARY_DIR}/screenshots)
  set_tests_properties(browser.playground PROPERTIES TIMEOUT 300 LABELS browser
    ENVIRONMENT "NODE_PATH=${CMAKE_BINARY_DIR}/web/node_modules;CBTREQ_CHROMIUM=${CBTREQ_CHROMIUM}")
elseif(CBTREQ_TOOL_TESTS)
  message(FATAL_ERROR "CBTREQ_TOOL_TESTS=ON needs the playground built (node, npm) and chromium (tools/packages-ci.txt)")
endif()
if(CBTREQ_NODE)  # the page's own modules (web/test/): where a problem is marked, the shared link
  add_test(NAME web.unit COMMAND ${CBTREQ_NODE} --test web/test/locate.test.js web/test/share.test.js
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
endif()
if(CBTREQ_DOT)
  add_test(NAME render.dot_reads_every_example
    COMMAND sh -c "for f in examples/*.json examples/*.xml; do case $f in *.expected.json) continue;; esac; \
                   picture=$($<TARGET_FILE:cbtreq> render --format dot $f) || { echo \"cbtreq render failed on $f\"; exit 1; }; \
                   printf '%s' \"$picture\" | ${CBTREQ_DOT} -Tsvg >/dev/null || { echo \"dot refused the picture of $f\"; exit 1; }; done"
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
elseif(CBTREQ_TOOL_TESTS)
  message(FATAL_ERROR "CBTREQ_TOOL_TESTS=ON needs Graphviz's dot (tools/packages-ci.txt)")
endif()
