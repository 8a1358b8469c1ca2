#!/usr/bin/env python3
"""One participant's permissions document, least privilege (docs/security.md has the table):
    permissions.py WHO SUBJECT NOT_BEFORE NOT_AFTER > permissions.xml
WHO is sim, manager, recorder, operator or robot_<id>. A robot writes its pose, torque, link
reports and link answers only in its own partition (robot_<id>): a keyed topic alone cannot tell
the permissions which robot's instance a writer writes, a partition can. Everyone else reads those
topics in partition robot_*."""
import sys
from xml.sax.saxutils import escape

who, subject, not_before, not_after = sys.argv[1:5]
W, T, P, Q, S, R, POSE, L, NQ, NS = ("echelon/world_state", "echelon/wheel_torque", "echelon/formation_plan",
                                     "echelon/formation_request", "echelon/formation_status",
                                     "echelon/service_ready", "echelon/robot_pose", "echelon/link_status",
                                     "echelon/net_request", "echelon/net_status")
ROBOTS = [T, POSE, L, NS]  # written by a robot, in its own partition
EVERY = ["*"]              # the readers of the ready words read every speaker's partition
ROS2 = ["rt/*"]            # the ROS 2 bridge's topics (it runs as the operator)

# (publish, subscribe): lists of (topics, partitions or None)
if who.startswith("robot_"):
    rules = ([(ROBOTS + [R], [who])],
             [([W, P, NQ], None), ([POSE], ["robot_*"])])
else:
    rules = {
        # The simulator writes the world, and plans too: the plan in force again every second, and
        # the supervisor's when a leader is lost.
        # Its words (ready.hpp: that it ran to the end) in its own partition, as every service's.
        "sim": ([([W, P], None), ([R], ["service_sim"])], [([P], None), ([T], ["robot_*"]), ([R], EVERY)]),
        "manager": ([([P, S], None), ([R], ["service_manager"])], [([P, Q, W], None)]),
        # The recorder reads everything; it writes only its word that it is ready.
        "recorder": ([([R], ["service_recorder"])],
                     [([W, P, Q, S, NQ], None), (ROBOTS, ["robot_*"]), ([R], EVERY)]),
        # The operator's tools (formation, net, status, monitor, the ROS 2 bridge, the launcher's
        # probe): requests, and what they show.
        "operator": ([([Q, NQ] + ROS2, None)], [([W, P, S] + ROS2, None), (ROBOTS, ["robot_*"])]),
    }[who]


def rule(kind, topics, partitions):
    """One allow_rule per (topics, partitions): Fast DDS 2.9 checks a writer's topic and its
    partitions against a rule's entries separately, so an entry without partitions (the ready
    word) beside one with them would let any of the rule's topics be written outside any
    partition."""
    out = ["      <allow_rule>",
           "        <domains><id_range><min>0</min><max>232</max></id_range></domains>",
           "        <%s>" % kind,
           "          <topics>%s</topics>" % "".join("<topic>%s</topic>" % escape(t) for t in topics)]
    if partitions:
        out.append("          <partitions>%s</partitions>" % "".join("<partition>%s</partition>" % escape(p) for p in partitions))
    out += ["        </%s>" % kind, "      </allow_rule>"]
    return "\n".join(out)


publish, subscribe = rules
rules_xml = "\n".join([rule("publish", t, p) for t, p in publish] + [rule("subscribe", t, p) for t, p in subscribe])
print("""<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="%s">
      <subject_name>%s</subject_name>
      <validity><not_before>%s</not_before><not_after>%s</not_after></validity>
%s
      <default>DENY</default>
    </grant>
  </permissions>
</dds>""" % (escape(who), escape(subject), not_before, not_after, rules_xml))
