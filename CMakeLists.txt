cmake_minimum_required(VERSION 3.25)
project(cbtreq VERSION 0.22.0 LANGUAGES CXX)

# Every dependency is a Debian 12 package, found here; nothing is vendored or downloaded.
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(CBTREQ_WERROR "Treat warnings as errors" OFF)
option(CBTREQ_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CBTREQ_TSAN "Build with ThreadSanitizer" OFF)
option(CBTREQ_BENCH "Build the benchmarks" ON)
option(CBTREQ_TESTS "Build the tests (needs GoogleTest)" ON)
option(CBTREQ_FUZZ "Build the libFuzzer harnesses of tests/fuzz (clang only), with ASan and UBSan" OFF)

set(CMAKE_EXPORT_COMPILE_COMMANDS ON)  # for clang-tidy (tools/complexity) and editors

# The project's warnings, on every target of its own (not on the dependencies' headers).
# -Wconversion with g++ only: clang's includes -Wsign-conversion, which the STL's size_t
# arithmetic would drown in.
add_library(cbtreq_warnings INTERFACE)
target_compile_options(cbtreq_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
  $<$<CXX_COMPILER_ID:GNU>:-Wconversion> $<$<BOOL:${CBTREQ_WERROR}>:-Werror>)
# g++ 12 at -O3 (Release) reports -Wrestrict inside libstdc++'s string concatenation, a known
# false positive (GCC bug 105329, fixed in 13): kept a warning there, never an error.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(cbtreq_warnings INTERFACE -Wno-error=restrict)
endif()
# The sanitizers' instrumentation at -O1 (the asan and tsan presets) makes g++ 12 report
# -Wmaybe-uninitialized inside libstdc++ (std::regex's std::function moves), false positives
# the release build at -O2 does not see: there the warning stays an error.
if((CBTREQ_SANITIZE OR CBTREQ_TSAN) AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(cbtreq_warnings INTERFACE -Wno-maybe-uninitialized)
endif()
# A unity build (-DCMAKE_UNITY_BUILD=ON: ./tools/test's builds) compiles the sources in batches,
# each header parsed once a batch instead of once a file (docs/design.md, "Measured choices").
# g++ then takes a class that holds a type of its file's anonymous namespace for one in a
# header (-Wsubobject-linkage), which it is not: each batch is one translation unit.
if(CMAKE_UNITY_BUILD AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(cbtreq_warnings INTERFACE -Wno-subobject-linkage)
endif()
if(CBTREQ_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(CBTREQ_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(CBTREQ_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(Z3 REQUIRED IMPORTED_TARGET z3)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
# server/connection.hpp relies on cpp-httplib's internals as 0.11.4 has them (the list is there).
find_file(CBTREQ_HTTPLIB_HEADER httplib.h HINTS ${HTTPLIB_INCLUDE_DIRS} REQUIRED)
file(STRINGS "${CBTREQ_HTTPLIB_HEADER}" CBTREQ_HTTPLIB_DEFINE REGEX "^#define CPPHTTPLIB_VERSION ")
string(REGEX REPLACE ".*\"(.*)\".*" "\\1" CBTREQ_HTTPLIB_VERSION "${CBTREQ_HTTPLIB_DEFINE}")
if(NOT CBTREQ_HTTPLIB_VERSION STREQUAL "0.11.4")
  message(FATAL_ERROR "cpp-httplib ${CBTREQ_HTTPLIB_VERSION} found (${CBTREQ_HTTPLIB_HEADER}); cbtreq needs 0.11.4, "
                      "Debian 12's libcpp-httplib-dev: server/connection.hpp uses its internals (the list is at its top)")
endif()
pkg_check_modules(PUGIXML REQUIRED IMPORTED_TARGET pugixml)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(Threads REQUIRED)
find_package(ZLIB REQUIRED)  # request bodies in gzip or deflate (server/content_coding.hpp)
find_package(CLI11 2.1 CONFIG REQUIRED)  # the command line (server/cli.cpp), Debian's libcli11-dev
# CaDiCaL: the execution enumeration's SAT solver (core/engines/circuit_sat.hpp); Debian's
# libcadical-dev ships the header and a static library, no CMake or pkg-config file.
find_path(CADICAL_INCLUDE_DIR cadical.hpp REQUIRED)
find_library(CADICAL_LIBRARY NAMES libcadical.a cadical REQUIRED)
add_library(cadical STATIC IMPORTED)
set_target_properties(cadical PROPERTIES IMPORTED_LOCATION "${CADICAL_LIBRARY}" INTERFACE_INCLUDE_DIRECTORIES
                                                                               "${CADICAL_INCLUDE_DIR}")

# The version header, written at build time (each build looks at the commit again).
set(CBTREQ_GENERATED ${CMAKE_BINARY_DIR}/generated)
add_custom_target(cbtreq_version
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${CBTREQ_GENERATED}/cbtreq_version.h
          -DVERSION=${PROJECT_VERSION} -P ${CMAKE_SOURCE_DIR}/cmake/version.cmake
  BYPRODUCTS ${CBTREQ_GENERATED}/cbtreq_version.h
  COMMENT "cbtreq version header")

# core/, by stage (core/core.hpp is the map).
add_library(cbtcore STATIC
  core/model/validate.cpp core/model/assumption.cpp core/model/deadline.cpp
  core/semantics/schedule.cpp core/semantics/tick.cpp core/semantics/ternary_tick.cpp
  core/semantics/outcome_form.cpp
  core/encode/encoding.cpp core/encode/transition.cpp core/encode/plans.cpp core/encode/execution.cpp
  core/encode/smtlib.cpp core/encode/circuit_values.cpp core/encode/answer_circuit.cpp
  core/summaries/word_buffer.cpp core/summaries/pair_set.cpp core/summaries/pair_algebra.cpp
  core/summaries/liveness.cpp core/summaries/plans_summary.cpp core/summaries/plans_walk.cpp
  core/summaries/execution_summary.cpp core/summaries/execution_walk.cpp core/summaries/summarize.cpp
  core/engines/enumerate.cpp core/engines/circuit_sat.cpp core/engines/allsat_plans.cpp core/engines/allsat_execution.cpp core/engines/qe.cpp
  core/minimize/cube_matrix.cpp core/minimize/columns.cpp core/minimize/tautology.cpp core/minimize/expand.cpp
  core/minimize/irredundant.cpp core/minimize/minimize.cpp core/minimize/formula.cpp
  core/minimize/complement.cpp
  core/explain/plan_witness.cpp core/explain/state_check.cpp core/explain/nearest_fixes.cpp core/explain/failure_reasons.cpp core/explain/diagnose.cpp core/explain/compare.cpp
  core/explain/fragile.cpp core/explain/failure_profile.cpp core/explain/outcome_findings.cpp
  core/solve.cpp)
target_include_directories(cbtcore PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(cbtcore PUBLIC PkgConfig::Z3 Threads::Threads PRIVATE cadical cbtreq_warnings)

add_library(cbtapi STATIC
  api/json_pointer.cpp
  api/openapi.cpp
  api/option_table.cpp
  api/problem.cpp
  api/request.cpp api/suggest.cpp api/document_reader.cpp api/json_dom.cpp api/btcpp_xml.cpp api/btcpp_model.cpp api/btcpp_ports.cpp api/btcpp_script.cpp api/xml_text.cpp api/lint_report.cpp api/btcpp_export.cpp api/document_writer.cpp api/render.cpp
  api/response.cpp api/why.cpp
  api/version.cpp)
target_link_libraries(cbtapi PUBLIC cbtcore nlohmann_json::nlohmann_json PRIVATE PkgConfig::PUGIXML cbtreq_warnings)
target_include_directories(cbtapi PRIVATE ${CBTREQ_GENERATED})
add_dependencies(cbtapi cbtreq_version)

add_library(cbtsubprocess STATIC server/subprocess.cpp)  # spawned children, for the qe child and the bench
target_include_directories(cbtsubprocess PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(cbtsubprocess PRIVATE cbtreq_warnings)

include(cmake/web.cmake)
add_library(cbtserver STATIC server/admission.cpp server/cache.cpp server/cli.cpp server/cli_io.cpp server/config.cpp
  server/connection.cpp server/content_coding.cpp server/framing.cpp server/handlers.cpp server/http_server.cpp server/log.cpp server/port_file.cpp server/progress_line.cpp server/qe_child.cpp
  server/metrics.cpp ${CBTREQ_GENERATED}/web_assets.cpp)
add_dependencies(cbtserver cbtreq_web_assets)
target_link_libraries(cbtserver PUBLIC cbtapi cbtsubprocess spdlog::spdlog PkgConfig::HTTPLIB PRIVATE CLI11::CLI11 ZLIB::ZLIB cbtreq_warnings)

add_executable(cbtreq server/main.cpp server/malloc_tuning.cpp)
target_link_libraries(cbtreq PRIVATE cbtserver cbtreq_warnings)

# `cmake --install BUILD [--prefix P]`: the binary, the examples and the user's documents.
include(GNUInstallDirs)
install(TARGETS cbtreq RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY examples/ DESTINATION ${CMAKE_INSTALL_DATADIR}/cbtreq/examples)
install(FILES README.md LICENSE CHANGELOG.md DESTINATION ${CMAKE_INSTALL_DOCDIR})

enable_testing()
add_library(cbtbench STATIC bench/generators.cpp)  # the CBT families, for tests and benchmarks
target_link_libraries(cbtbench PUBLIC cbtcore PRIVATE cbtreq_warnings)
if(CBTREQ_TESTS)
  add_subdirectory(tests)
endif()
if(CBTREQ_BENCH)
  add_subdirectory(bench)
endif()
if(CBTREQ_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
