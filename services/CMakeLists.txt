configure_file(common/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/echelon/version.hpp)

# The only code that sees spdlog, yaml-cpp, CLI11 and (later) Fast DDS.
add_library(echelon_common
  common/src/log.cpp
  common/src/csv.cpp)
target_include_directories(echelon_common PUBLIC common/include
                                          ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(echelon_common PUBLIC echelon_simulator spdlog::spdlog)

add_executable(echelon
  cli/main.cpp
  cli/simulate.cpp
  cli/validate.cpp
  cli/fis.cpp)
target_link_libraries(echelon PRIVATE echelon_common echelon_validation echelon_controllers
                                      CLI11::CLI11)
