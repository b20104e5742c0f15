find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(cbtreq_tests
  random_test.cpp)
target_link_libraries(cbtreq_tests PRIVATE cbtapi GTest::gtest_main)
gtest_discover_tests(cbtreq_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
