find_package(GTest REQUIRED)
include(GoogleTest)

# The folders mirror the code's: tests/core/<stage>/<unit>_test.cpp tests core/<stage>/<unit>.cpp;
# tests/core/ itself holds the suites across stages (hand-worked trees through solve(), seeded
# random trees against brute force, budgets); tests/readme_test.cpp the documents' samples.
# Two binaries, by label: `unit` (core/ and api/: `ctest -L unit` is the quick loop) and
# `service` (server/ and the documents: sockets, subprocesses, the cbtreq binary).
set(CBTREQ_TEST_LIBS cbtserver cbtbench cbtreq_warnings GTest::gtest_main PkgConfig::PUGIXML ZLIB::ZLIB)
add_executable(cbtreq_unit_tests
  core/model/validate_test.cpp core/model/assumption_test.cpp core/model/deadline_test.cpp
  core/semantics/schedule_test.cpp core/semantics/tick_test.cpp core/semantics/ternary_tick_test.cpp
  core/encode/encoding_test.cpp core/encode/execution_test.cpp
  core/summaries/word_buffer_test.cpp core/summaries/pair_set_test.cpp core/summaries/pair_algebra_test.cpp
  core/summaries/liveness_test.cpp core/summaries/plans_summary_test.cpp core/summaries/plans_walk_test.cpp
  core/summaries/execution_walk_test.cpp
  core/engines/enumerate_test.cpp
  core/minimize/cube_matrix_test.cpp core/minimize/columns_test.cpp core/minimize/tautology_test.cpp
  core/minimize/minimize_test.cpp core/minimize/formula_test.cpp
  core/explain/plan_witness_test.cpp core/explain/state_check_test.cpp core/explain/diagnose_test.cpp
  core/explain/compare_test.cpp
  core/solve_test.cpp core/random_test.cpp core/budget_test.cpp
  api/btcpp_xml_test.cpp api/json_events_test.cpp api/option_table_test.cpp api/render_test.cpp api/request_test.cpp)
target_link_libraries(cbtreq_unit_tests PRIVATE ${CBTREQ_TEST_LIBS})
target_compile_definitions(cbtreq_unit_tests PRIVATE
  CBTREQ_BIN="$<TARGET_FILE:cbtreq>" CBTREQ_SOURCE_DIR="${CMAKE_SOURCE_DIR}")  # render_test runs the binary
add_dependencies(cbtreq_unit_tests cbtreq)
gtest_discover_tests(cbtreq_unit_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 LABELS unit)

add_executable(cbtreq_tests
  server/admission_test.cpp server/cache_test.cpp server/cli_test.cpp server/framing_test.cpp
  server/httplib_test.cpp server/server_test.cpp server/subprocess_test.cpp server/hostile_test.cpp
  server/page_test.cpp
  readme_test.cpp)
target_link_libraries(cbtreq_tests PRIVATE ${CBTREQ_TEST_LIBS})
target_compile_definitions(cbtreq_tests PRIVATE
  CBTREQ_BIN="$<TARGET_FILE:cbtreq>" CBTREQ_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(cbtreq_tests cbtreq)
gtest_discover_tests(cbtreq_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 LABELS service)

# The slow suite: `ctest -L slow` runs only it, `ctest -LE slow` everything else.
add_executable(cbtreq_slow_tests slow_test.cpp)
target_link_libraries(cbtreq_slow_tests PRIVATE cbtserver cbtbench cbtreq_warnings GTest::gtest_main)
target_compile_definitions(cbtreq_slow_tests PRIVATE CBTREQ_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
gtest_discover_tests(cbtreq_slow_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 1200 LABELS slow)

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
