find_package(benchmark REQUIRED)

add_executable(bench_simulator bench_simulator.cpp)
target_link_libraries(bench_simulator PRIVATE echelon_validation benchmark::benchmark)

find_package(PkgConfig REQUIRED)
pkg_check_modules(FUZZYLITE REQUIRED IMPORTED_TARGET fuzzylite)
add_executable(bench_controllers bench_controllers.cpp)
target_link_libraries(bench_controllers PRIVATE echelon_controllers benchmark::benchmark
                                                PkgConfig::FUZZYLITE)
target_compile_definitions(bench_controllers PRIVATE
  ECHELON_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")

# The raw DDS baseline of the control loop (bench/dds_loop.sh runs it beside echelon).
add_executable(bench_dds_pingpong bench_dds_pingpong.cpp)
target_link_libraries(bench_dds_pingpong PRIVATE echelon_dds)

# Planning a formation transition against one follower tick.
add_executable(bench_transition bench_transition.cpp)
target_link_libraries(bench_transition PRIVATE echelon_formation benchmark::benchmark)
target_compile_definitions(bench_transition PRIVATE
  ECHELON_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")

# The simulator's checkpoint against one control period of physics.
add_executable(bench_checkpoint bench_checkpoint.cpp)
target_link_libraries(bench_checkpoint PRIVATE echelon_common benchmark::benchmark)
target_compile_definitions(bench_checkpoint PRIVATE ECHELON_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The safety filter's cost per tick against one follower update.
add_executable(bench_safety bench_safety.cpp)
target_link_libraries(bench_safety PRIVATE echelon_formation echelon_simulator benchmark::benchmark)
target_compile_definitions(bench_safety PRIVATE ECHELON_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")

# Discovery of N robot-like participants, simple (initial peers) or through a discovery server
# (bench/discovery.sh).
add_executable(bench_discovery bench_discovery.cpp)
target_link_libraries(bench_discovery PRIVATE echelon_dds)
