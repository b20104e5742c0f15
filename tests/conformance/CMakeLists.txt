# The conformance suite (conformance_test.cpp), linked against BehaviorTree.CPP 4.10.0 built
# from the source that CBTREQ_BTCPP_SOURCE names (its release tarball or an unpacked folder,
# as ../shared/conformance/ holds it; nothing is fetched). Without it the suite is one test
# that says why it was skipped. CBTREQ_NAV2_SOURCE names Nav2's three control nodes (the folder
# ../shared/conformance/nav2-control-nodes holds, include/ and src/): compiled in, they tick the
# trees with recovery, pipeline_sequence and round_robin; without it those trees are skipped.
set(CBTREQ_NAV2_SOURCE "" CACHE PATH "Nav2's RecoveryNode, PipelineSequence and RoundRobin (include/, src/)")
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

set(nav2_sources "")
if(CBTREQ_NAV2_SOURCE)
  set(nav2_sources ${CBTREQ_NAV2_SOURCE}/src/recovery_node.cpp ${CBTREQ_NAV2_SOURCE}/src/pipeline_sequence.cpp
                   ${CBTREQ_NAV2_SOURCE}/src/round_robin_node.cpp)
  # their code as Nav2 ships it: its warnings are not ours (BT_REGISTER_NODES is an unused static)
  set_source_files_properties(${nav2_sources} PROPERTIES
    COMPILE_OPTIONS "-w;-isystem;${SOURCE_DIR}/include;-isystem;${CBTREQ_NAV2_SOURCE}/include" SKIP_UNITY_BUILD_INCLUSION ON)
else()
  message(STATUS "conformance suite: Nav2's control nodes skipped (no -DCBTREQ_NAV2_SOURCE=<nav2-control-nodes>)")
endif()
add_executable(cbtreq_conformance_tests conformance_test.cpp runtime.cpp ${nav2_sources})
add_dependencies(cbtreq_conformance_tests btcpp)
set(runtime_options "-isystem;${SOURCE_DIR}/include")
if(CBTREQ_NAV2_SOURCE)
  set(runtime_options "${runtime_options};-isystem;${CBTREQ_NAV2_SOURCE}/include;-DCBTREQ_NAV2=1")
  target_compile_definitions(cbtreq_conformance_tests PRIVATE CBTREQ_NAV2=1)
endif()
set_source_files_properties(runtime.cpp PROPERTIES COMPILE_OPTIONS "${runtime_options}" SKIP_UNITY_BUILD_INCLUSION ON)
target_link_libraries(cbtreq_conformance_tests PRIVATE ${CBTREQ_TEST_LIBS}
  ${btcpp_build}/libbehaviortree_cpp.a ${btcpp_build}/3rdparty/tinyxml2/libtinyxml2.a
  ${btcpp_build}/3rdparty/minitrace/libminitrace.a Threads::Threads ${CMAKE_DL_LIBS})
target_compile_definitions(cbtreq_conformance_tests PRIVATE CBTREQ_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  CBTREQ_REAL_TREES="${CBTREQ_REAL_TREES}")
cbtreq_add_gtests(cbtreq_conformance_tests conformance 1200)
