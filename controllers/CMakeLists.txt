add_library(echelon_controllers
  src/fuzzy.cpp)
target_include_directories(echelon_controllers PUBLIC include)
target_link_libraries(echelon_controllers PUBLIC Eigen3::Eigen)
