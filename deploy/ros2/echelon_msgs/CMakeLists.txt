# A ROS 2 package (colcon build in a ROS 2 workspace), not part of echelon's own build: it gives
# ROS 2 nodes the types of the bridge's /formation/request and /formation/status (docs/ros2.md).
cmake_minimum_required(VERSION 3.8)
project(echelon_msgs)
find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
rosidl_generate_interfaces(${PROJECT_NAME} "msg/FormationRequest.msg" "msg/FormationStatus.msg")
ament_package()
