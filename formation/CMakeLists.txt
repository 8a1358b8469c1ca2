# Pure core: formations, the per-robot decision logic and the in-process lockstep run.
add_library(echelon_formation
  src/plan.cpp
  src/agent.cpp
  src/reference_filter.cpp
  src/footprint.cpp
  src/transition.cpp
  src/network.cpp
  src/fleet.cpp
  src/supervisor.cpp
  src/run.cpp
  src/metrics.cpp
  src/safety.cpp)
target_include_directories(echelon_formation PUBLIC include)
target_link_libraries(echelon_formation PUBLIC echelon_controllers echelon_simulator)
