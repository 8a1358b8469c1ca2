add_library(echelon_simulator
  src/robot_model.cpp
  src/dynamics.cpp
  src/general_form.cpp
  src/world.cpp
  src/motor_driver.cpp
  src/open_loop.cpp)
target_include_directories(echelon_simulator PUBLIC include)
target_link_libraries(echelon_simulator PUBLIC Eigen3::Eigen)
