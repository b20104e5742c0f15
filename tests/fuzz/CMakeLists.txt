# libFuzzer harnesses (clang only: configure with CMAKE_CXX_COMPILER=clang++-14 and
# -DCBTREQ_FUZZ=ON; tools/fuzz does). Seed corpora are in corpus/<harness>/.
foreach(harness fuzz_request fuzz_solve)
  add_executable(${harness} ${harness}.cpp)
  target_link_libraries(${harness} PRIVATE cbtapi cbtreq_warnings)
  target_link_options(${harness} PRIVATE -fsanitize=fuzzer)
endforeach()
