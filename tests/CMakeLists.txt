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

echelon_gtest(test_controllers controllers/test_fuzzy.cpp controllers/test_follower.cpp
              controllers/test_tracking.cpp
              controllers/alloc_counter.cpp)
target_link_libraries(test_controllers PRIVATE echelon_controllers echelon_simulator)
target_compile_definitions(test_controllers PRIVATE ECHELON_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")

add_test(NAME structure.pure_cores
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/structure/check_pure_cores.sh ${PROJECT_SOURCE_DIR})

include(cli/cli_tests.cmake)

# fuzzylite 6.0 (LGPL-3+, Debian) is the reference in tests and benchmarks only; the echelon
# executable does not link it.
find_package(PkgConfig REQUIRED)
pkg_check_modules(FUZZYLITE REQUIRED IMPORTED_TARGET fuzzylite)
echelon_gtest(test_fuzzy_differential controllers/test_fuzzy_differential.cpp)
target_link_libraries(test_fuzzy_differential PRIVATE echelon_controllers PkgConfig::FUZZYLITE)
target_compile_definitions(test_fuzzy_differential PRIVATE
  ECHELON_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
