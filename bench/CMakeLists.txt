add_executable(cbtreq_bench bench_table.cpp)
target_link_libraries(cbtreq_bench PRIVATE cbtbench cbtsubprocess cbtreq_warnings)

add_executable(cbtreq_gen cbt_json.cpp)
target_link_libraries(cbtreq_gen PRIVATE cbtapi cbtbench cbtreq_warnings)

add_executable(cbtreq_echo echo_server.cpp)
target_link_libraries(cbtreq_echo PRIVATE PkgConfig::HTTPLIB Threads::Threads cbtreq_warnings)

find_package(benchmark REQUIRED)
add_executable(cbtreq_parse_bench parse_bench.cpp)
target_compile_definitions(cbtreq_parse_bench PRIVATE CBTREQ_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
find_package(simdjson CONFIG REQUIRED)  # the floor it would give a reader (parse_bench.cpp)
target_link_libraries(cbtreq_parse_bench PRIVATE cbtapi cbtbench cbtreq_warnings benchmark::benchmark
  nlohmann_json::nlohmann_json simdjson::simdjson)

add_executable(cbtreq_explain_bench explain_bench.cpp)
target_link_libraries(cbtreq_explain_bench PRIVATE cbtcore cbtbench cbtreq_warnings benchmark::benchmark)

add_executable(cbtreq_circuit_sat_bench circuit_sat_bench.cpp)
target_link_libraries(cbtreq_circuit_sat_bench PRIVATE cbtcore cbtbench cbtreq_warnings)
