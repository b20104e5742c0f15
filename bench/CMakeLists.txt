add_executable(cbtreq_bench bench_table.cpp)
target_link_libraries(cbtreq_bench PRIVATE cbtbench)
