#!/usr/bin/env python3
"""The ROS 2 messages of idl/ros2/ros2_interfaces.idl as ROS 2 names them on DDS, for Cyclone's
idlc: what rosidl does for its DDS vendors. Each struct `pkg::msg::Name` becomes
`pkg::msg::dds_::Name_` (so the type names match ROS 2's, as fastddsgen -typeros2 gives them),
and the members fastddsgen needed renamed (`pose_`, ...) get their .msg names back.

    ros2_dds_idl.py IN.idl OUT.idl
"""
import re
import sys

text = open(sys.argv[1]).read()
text = re.sub(r"//[^\n]*", "", text)
# References to a message type: pkg::msg::Name -> pkg::msg::dds_::Name_.
text = re.sub(r"\b(\w+)::msg::(\w+)\b", r"\1::msg::dds_::\2_", text)
# Declarations: struct Name { ... }; inside `module msg` -> inside `module dds_`, named Name_.
text = re.sub(r"struct (\w+) \{", r"module dds_ { struct \1_ {", text)
text = re.sub(r"(struct \w+_ \{(?:[^{}]*)\};)", r"\1 };", text)
# Members renamed for fastddsgen (IDL identifiers collide case-insensitively with type names):
# no longer needed once the types are named Name_.
text = re.sub(r"\b(pose|twist|transform|clock)_;", r"\1;", text)
open(sys.argv[2], "w").write(text)
