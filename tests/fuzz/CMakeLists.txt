# libFuzzer harnesses (clang only: configure with CMAKE_CXX_COMPILER=clang++-14 and
# -DCBTREQ_FUZZ=ON; tools/fuzz does). Seed corpora are in corpus/<harness>/ (fuzz_json starts
# from fuzz_request's).
foreach(harness fuzz_request fuzz_solve fuzz_json fuzz_xml)
  add_executable(${harness} ${harness}.cpp)
  target_link_libraries(${harness} PRIVATE cbtapi cbtreq_warnings)
  target_link_options(${harness} PRIVATE -fsanitize=fuzzer)
endforeach()
