#!/usr/bin/env python3
"""Endpoints take their QoS profile from one table (services/common/include/echelon/common/
endpoints.hpp): no writer or reader profile name of the QoS file is spelled elsewhere in
services/ or bench/, every profile the table names is a writer or reader profile of the file,
and every writer or reader profile of the file is named in the table (none is left unused).
Participant profiles (echelon.participant) are not endpoints' and not checked here.

    check_endpoints.py ROOT
"""
import pathlib
import re
import sys
import xml.etree.ElementTree as ET

root = pathlib.Path(sys.argv[1])
qos = root / "deploy/qos/loopback.xml"
table = root / "services/common/include/echelon/common/endpoints.hpp"

xml_profiles = {e.get("profile_name") for e in ET.parse(qos).iter()
                if e.tag.split("}")[-1] in ("data_writer", "data_reader")}
table_profiles = set(re.findall(r'"(echelon\.[A-Za-z0-9_.]+)"', table.read_text()))
problems = [f"{table.relative_to(root)}: {p} is no data_writer or data_reader profile of "
            f"{qos.relative_to(root)}" for p in sorted(table_profiles - xml_profiles)]
problems += [f"{qos.relative_to(root)}: {p} is not named in {table.relative_to(root)}"
             for p in sorted(xml_profiles - table_profiles)]

literal = re.compile('"(' + "|".join(re.escape(p) for p in sorted(xml_profiles)) + ')"')
files = [f for d in ("services", "bench") for f in sorted((root / d).rglob("*"))
         if f.suffix in (".cpp", ".hpp", ".h") and f != table]
for f in files:
    for n, line in enumerate(f.read_text().splitlines(), 1):
        for m in literal.finditer(line):
            problems.append(f"{f.relative_to(root)}:{n}: the profile {m.group(1)} spelled out "
                            "(take it from the endpoints table)")

# The fleet bounds the table states are the IDL's.
idl = (root / "idl/echelon.idl").read_text()
for name, pattern in (("kMaxWorldRobots", r"sequence<RobotState, (\d+)> robots;"),
                      ("kMaxPlanAssignments", r"sequence<Assignment, (\d+)> assignments;")):
    stated = re.search(name + r" = (\d+);", table.read_text())
    bound = re.search(pattern, idl)
    if not stated or not bound or stated.group(1) != bound.group(1):
        problems.append(f"{table.relative_to(root)}: {name} is not the bound of idl/echelon.idl "
                        f"({bound.group(1) if bound else 'not found'})")

if problems:
    print("\n".join(problems))
    sys.exit(1)
print(f"{len(xml_profiles)} writer and reader profiles, all in the endpoints table and named "
      f"nowhere else in {len(files)} files of services/ and bench/")
