# The conformance suite (conformance_test.cpp), linked against BehaviorTree.CPP 4.10.0 built
# from the source that CBTREQ_BTCPP_SOURCE names (its release tarball or an unpacked folder,
# as ../shared/conformance/ holds it; nothing is fetched). Without it the suite is one test
# that says why it was skipped.
set(CBTREQ_BTCPP_SOURCE "" CACHE PATH "BehaviorTree.CPP 4.10.0's source (tarball or folder): builds the conformance suite")
if(NOT CBTREQ_BTCPP_SOURCE)
  message(STATUS "conformance suite: skipped (no -DCBTREQ_BTCPP_SOURCE=<BehaviorTree.CPP-4.10.0.tar.gz>)")
  add_test(NAME conformance.skipped COMMAND sh -c
    "echo 'conformance suite skipped: configure with -DCBTREQ_BTCPP_SOURCE=<BehaviorTree.CPP-4.10.0 tarball or folder> (README, Conformance)'; exit 77")
  set_tests_properties(conformance.skipped PROPERTIES SKIP_RETURN_CODE 77 LABELS conformance)
  return()
endif()

include(ExternalProject)
if(IS_DIRECTORY "${CBTREQ_BTCPP_SOURCE}")
  set(btcpp_from SOURCE_DIR "${CBTREQ_BTCPP_SOURCE}")
else()
  set(btcpp_from URL "${CBTREQ_BTCPP_SOURCE}")
endif()
set(btcpp_build ${CMAKE_BINARY_DIR}/btcpp-build)
ExternalProject_Add(btcpp
  ${btcpp_from}
  PREFIX ${CMAKE_BINARY_DIR}/btcpp
  BINARY_DIR ${btcpp_build}
  CMAKE_ARGS -DCMAKE_BUILD_TYPE=Release -DBTCPP_SHARED_LIBS=OFF -DBUILD_TESTING=OFF -DBTCPP_EXAMPLES=OFF
             -DBTCPP_GROOT_INTERFACE=OFF -DBTCPP_SQLITE_LOGGING=OFF -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER}
  INSTALL_COMMAND ""
  BUILD_BYPRODUCTS ${btcpp_build}/libbehaviortree_cpp.a ${btcpp_build}/3rdparty/tinyxml2/libtinyxml2.a
                   ${btcpp_build}/3rdparty/minitrace/libminitrace.a)
ExternalProject_Get_Property(btcpp SOURCE_DIR)

add_executable(cbtreq_conformance_tests conformance_test.cpp runtime.cpp)
add_dependencies(cbtreq_conformance_tests btcpp)
set_source_files_properties(runtime.cpp PROPERTIES COMPILE_OPTIONS "-isystem;${SOURCE_DIR}/include" SKIP_UNITY_BUILD_INCLUSION ON)
target_link_libraries(cbtreq_conformance_tests PRIVATE ${CBTREQ_TEST_LIBS}
  ${btcpp_build}/libbehaviortree_cpp.a ${btcpp_build}/3rdparty/tinyxml2/libtinyxml2.a
  ${btcpp_build}/3rdparty/minitrace/libminitrace.a Threads::Threads ${CMAKE_DL_LIBS})
target_compile_definitions(cbtreq_conformance_tests PRIVATE CBTREQ_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
cbtreq_add_gtests(cbtreq_conformance_tests conformance 1200)
