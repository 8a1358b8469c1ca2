add_library(echelon_controllers
  src/fuzzy.cpp
  src/fll_parser.cpp
  src/planner.cpp
  src/follower.cpp
  src/paths.cpp
  src/tracking.cpp
  src/baselines.cpp
  src/control_law.cpp)
target_include_directories(echelon_controllers PUBLIC include)
target_link_libraries(echelon_controllers PUBLIC Eigen3::Eigen)
