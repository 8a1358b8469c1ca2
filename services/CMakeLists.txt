configure_file(common/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/echelon/version.hpp)

# The only code that sees spdlog, yaml-cpp, CLI11 and (later) Fast DDS.
add_library(echelon_common
  common/src/log.cpp
  common/src/csv.cpp
  common/src/scenario.cpp
  common/src/results.cpp
  common/src/switch_log.cpp
  common/src/checkpoint.cpp)
target_include_directories(echelon_common PUBLIC common/include
                                          ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(echelon_common PUBLIC echelon_formation spdlog::spdlog yaml-cpp)

# The DDS adapters.
add_library(echelon_dds
  common/src/dds.cpp
  common/src/convert.cpp
  common/src/plans.cpp
  common/src/inbound.cpp
  common/src/ready.cpp
  common/src/impaired_transport.cpp
  common/src/topics.cpp)
target_link_libraries(echelon_dds PUBLIC echelon_common echelon_idl fastrtps fastcdr)
target_compile_definitions(echelon_dds PRIVATE
  ECHELON_DEFAULT_QOS="${PROJECT_SOURCE_DIR}/deploy/qos/loopback.xml")

# The manager's request handling, apart from its DDS loop (the fuzz target links it too).
add_library(echelon_manager manager/request_desk.cpp)
target_include_directories(echelon_manager PUBLIC manager)
target_link_libraries(echelon_manager PUBLIC echelon_common)

find_package(Threads REQUIRED)
add_executable(echelon
  cli/main.cpp
  cli/simulate.cpp
  cli/validate.cpp
  cli/fis.cpp
  cli/services.cpp
  cli/operator.cpp
  run/launcher.cpp
  sweep/sweep.cpp
  sim/sim_service.cpp
  robot/robot_service.cpp
  manager/manager_service.cpp
  record/record_service.cpp)
target_link_libraries(echelon PRIVATE echelon_dds echelon_manager echelon_common echelon_validation echelon_controllers
                                      CLI11::CLI11 Threads::Threads)
# echelon sweep draws its heatmaps with the project's tools/plot_sweep.py.
target_compile_definitions(echelon PRIVATE ECHELON_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
