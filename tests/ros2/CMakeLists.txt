# The ROS 2 bridge read by another vendor: Cyclone DDS (Debian's cyclonedds-dev and
# cyclonedds-tools; scripts/setup.sh test installs them) on the bridge's ROS 2 IDL, turned into
# the names ROS 2 gives its types on DDS (ros2_dds_idl.py). Without Cyclone the test is still
# there, and fails saying what to install.
find_package(CycloneDDS CONFIG QUIET)
find_program(CYCLONE_IDLC idlc)  # Debian's cyclonedds-tools (not a target of the CMake package)
if(CycloneDDS_FOUND AND CYCLONE_IDLC)
  enable_language(C)
  set(gen ${CMAKE_CURRENT_BINARY_DIR}/generated)
  add_custom_command(
    OUTPUT ${gen}/ros2_dds.c ${gen}/ros2_dds.h
    COMMAND ${CMAKE_COMMAND} -E make_directory ${gen}
    COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/ros2_dds_idl.py
            ${PROJECT_SOURCE_DIR}/idl/ros2/ros2_interfaces.idl ${gen}/ros2_dds.idl
    COMMAND ${CYCLONE_IDLC} -o ${gen} ${gen}/ros2_dds.idl
    DEPENDS ${PROJECT_SOURCE_DIR}/idl/ros2/ros2_interfaces.idl ${CMAKE_CURRENT_SOURCE_DIR}/ros2_dds_idl.py
    COMMENT "idlc (Cyclone DDS) on the ROS 2 IDL"
    VERBATIM)
  add_executable(ros2_reader ros2_reader.c ${gen}/ros2_dds.c)
  target_include_directories(ros2_reader PRIVATE ${gen})
  target_link_libraries(ros2_reader PRIVATE CycloneDDS::ddsc)
  # Not our code's sanitizers: Cyclone's library is not built with them.
  target_compile_options(ros2_reader PRIVATE -fno-sanitize=all)
  target_link_options(ros2_reader PRIVATE -fno-sanitize=all)
  set(ECHELON_ROS2_READER $<TARGET_FILE:ros2_reader> PARENT_SCOPE)
else()
  set(ECHELON_ROS2_READER "missing:cyclonedds-dev and cyclonedds-tools are not installed (scripts/setup.sh test installs them)" PARENT_SCOPE)
endif()
