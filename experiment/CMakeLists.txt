# Pure core: the experiment around the agents: the simulator's side of a lockstep tick (the
# fleet), the in-process run, and the metrics tallied from trajectory rows.
add_library(echelon_experiment
  src/fleet.cpp
  src/run.cpp
  src/metrics.cpp)
target_include_directories(echelon_experiment PUBLIC include)
target_link_libraries(echelon_experiment PUBLIC echelon_formation echelon_simulator)
