# A formation switch for a running echelon fleet (topic /formation/request; docs/ros2.md).
# Mirrored field for field by idl/ros2/ros2_interfaces.idl (echelon_msgs::msg::FormationRequest).

# Echoed in the answer on /formation/status.
uint32 request_id
# A shape the formation manager offers (config/formations; `echelon formation list`).
string shape
# The sim time it takes effect at, s; 0 or negative: as soon as possible.
float64 at_time
