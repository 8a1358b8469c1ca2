# Pure core: formations, plans and the per-robot decision logic (the agent, its network view,
# planned transitions, the supervisor, the safety filter). No simulator: an agent only sees
# measurements (experiment/ runs agents against the simulator).
add_library(echelon_formation
  src/plan.cpp
  src/agent.cpp
  src/reference_filter.cpp
  src/footprint.cpp
  src/transition.cpp
  src/network.cpp
  src/supervisor.cpp
  src/safety.cpp)
target_include_directories(echelon_formation PUBLIC include)
target_link_libraries(echelon_formation PUBLIC echelon_controllers)
