#!/usr/bin/env python3
"""echelon_msgs as ROS 2 builds it (deploy/ros2/echelon_msgs/msg/*.msg) and as the bridge speaks
it (idl/ros2/ros2_interfaces.idl) must be the same fields in the same order with the same types:
CDR is positional, so a field added to one and not the other garbles every sample.

    check_ros2_msgs.py ROOT
"""
import pathlib
import re
import sys

root = pathlib.Path(sys.argv[1])
ros_to_idl = {"bool": "boolean", "byte": "octet", "uint8": "octet", "int8": "int8", "int16": "short",
              "uint16": "unsigned short", "int32": "long", "uint32": "unsigned long", "int64": "long long",
              "uint64": "unsigned long long", "float32": "float", "float64": "double", "string": "string"}

idl = re.sub(r"//[^\n]*", "", (root / "idl/ros2/ros2_interfaces.idl").read_text())
module = re.search(r"module echelon_msgs \{ module msg \{(.*?)\}; \};", idl, re.S).group(1)
structs = {name: [tuple(f.rsplit(None, 1)) for f in body.replace("\n", " ").split(";") if f.strip()]
           for name, body in re.findall(r"struct (\w+) \{(.*?)\};", module, re.S)}
problems = []
msgs = sorted((root / "deploy/ros2/echelon_msgs/msg").glob("*.msg"))
for path in msgs:
    fields = []
    for line in path.read_text().splitlines():
        line = line.split("#", 1)[0].strip()
        if not line or "=" in line:  # comments, constants
            continue
        ros_type, name = line.split()[:2]
        fields.append((ros_to_idl.get(ros_type, ros_type), name))
    idl_fields = [(t.strip(), n.strip()) for t, n in structs.get(path.stem, [])]
    if fields != idl_fields:
        problems.append("%s: %s, but the IDL's echelon_msgs::msg::%s has %s" % (path.relative_to(root), fields, path.stem, idl_fields))
for name in sorted(set(structs) - {p.stem for p in msgs}):
    problems.append("echelon_msgs::msg::%s is in the IDL but has no .msg in deploy/ros2/echelon_msgs/msg" % name)
for p in problems:
    print(p)
print("%d echelon_msgs messages checked" % len(msgs))
sys.exit(1 if problems or not msgs else 0)
