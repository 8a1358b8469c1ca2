# Radio channels behind the formation network (formation/channel.hpp): network simulators in
# adapters of their own, as Fast DDS is in services/.
#
# ns-3 (Debian's libns3-dev, 3.37) is a module, loaded by the run that makes a channel
# (ns3_channel.hpp says why). Its libraries are found one by one: Debian's CMake package names
# programs of another package (ns3::raw-sock-creator) and fails without them, and its
# pkg-config files link libgsl.so, which only libgsl-dev provides.
find_path(NS3_INCLUDE_DIR ns3/wifi-helper.h REQUIRED)
add_library(echelon::ns3 INTERFACE IMPORTED)
target_include_directories(echelon::ns3 INTERFACE ${NS3_INCLUDE_DIR})
foreach(module wifi internet mobility propagation network core)
  find_library(NS3_${module}_LIBRARY ns3-${module} REQUIRED)
  target_link_libraries(echelon::ns3 INTERFACE ${NS3_${module}_LIBRARY})
endforeach()

add_library(echelon_ns3 MODULE ns3/src/ns3_channel.cpp)
target_link_libraries(echelon_ns3 PRIVATE echelon_formation echelon::ns3)
set_target_properties(echelon_ns3 PROPERTIES POSITION_INDEPENDENT_CODE ON)

# What the rest links: the factory that loads the module (no ns-3 in it).
add_library(echelon_channels ns3/src/ns3_loader.cpp)
target_include_directories(echelon_channels PUBLIC ns3/include)
target_link_libraries(echelon_channels PUBLIC echelon_formation PRIVATE ${CMAKE_DL_LIBS})
target_compile_definitions(echelon_channels PRIVATE
                           ECHELON_NS3_MODULE_BUILT="$<TARGET_FILE:echelon_ns3>")
add_dependencies(echelon_channels echelon_ns3)
