find_package(GTest REQUIRED)
include(GoogleTest)

# Tests mirror the source tree: pure cores first, then the reference engines, then the CLI.
function(echelon_gtest name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

echelon_gtest(test_simulator simulator/test_dynamics.cpp simulator/test_world.cpp)
target_link_libraries(test_simulator PRIVATE echelon_simulator)

echelon_gtest(test_validation validation/test_mujoco.cpp)
target_link_libraries(test_validation PRIVATE echelon_validation)

add_test(NAME structure.pure_cores
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/structure/check_pure_cores.sh ${PROJECT_SOURCE_DIR})

include(cli/cli_tests.cmake)
