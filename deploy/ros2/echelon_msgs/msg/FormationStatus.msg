# The formation manager's answer to a FormationRequest (topic /formation/status).
# Mirrored field for field by idl/ros2/ros2_interfaces.idl (echelon_msgs::msg::FormationStatus).

# The request's request_id.
uint32 request_id
bool accepted
# Why it was refused, or what was done.
string reason
# The epoch of the plan it made (0 when refused).
uint32 epoch
