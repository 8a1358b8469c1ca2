#!/usr/bin/python3
"""The committed circle column as a real-time run over an impaired wire, for the transport
experiments (tools/sim_vs_transport.sh, tools/qos_compare.sh): 30 s at 1 x real time, the
transport model at DELAY_MS and LOSS on every robot-to-robot link, delay compensation on.
Prints the scenario; paths are made absolute so the file can live anywhere.

usage: tools/transport_scenario.py ROOT DELAY_MS LOSS > scenario.yaml
"""
import re
import sys

root, delay, loss = sys.argv[1:4]
s = open(root + "/scenarios/circle-column.yaml").read().replace("../config", root + "/config")
s = re.sub(r"(?m)^duration_s: .*$", "duration_s: 30", s)
s = re.sub(r"(?ms)^timing:\n(  .*?\n)+", "timing: {mode: realtime, realtime_factor: 1, control_period_s: 0.02, "
           "physics_substeps: 20, torque_lifespan_s: 0.1}\n", s)
s += ("network:\n  model: transport\n  links: [{from: '*', to: '*', delay_ms: %s, loss: %s}]\n"
      "  compensation: {max_age_s: 0.5}\n" % (delay, loss))
print(s, end="")
