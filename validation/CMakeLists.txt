# MuJoCo stands in for the paper's ADAMS: an independent multi-body model of the same robot.
add_library(echelon_validation
  src/mujoco_robot.cpp
  src/cases.cpp)
target_include_directories(echelon_validation PUBLIC include)
target_link_libraries(echelon_validation PUBLIC echelon_simulator PRIVATE echelon::mujoco)
