# A run over three hosts (echelon run SCENARIO --hosts deploy/hosts/three-hosts.yaml): host a
# runs the simulator, manager, recorder and a Fast DDS discovery server; b and c two robots
# each (the README's circle column: robots 0-3). The hosts here are the network namespaces that
# `scripts/netns-hosts up echelon- a b c` makes on this machine (10.77.0.1-3); on real machines,
# give their addresses and drop `exec` (docs/deployment.md).
discovery: server          # or peers: simple discovery with every host's address as initial peer
discovery_port: 11811
hosts:
  a:
    address: 10.77.0.1
    services: [sim, manager, recorder, discovery_server]
    exec: [ip, netns, exec, echelon-a]
  b:
    address: 10.77.0.2
    robots: [0, 1]
    exec: [ip, netns, exec, echelon-b]
  c:
    address: 10.77.0.3
    robots: [2, 3]
    exec: [ip, netns, exec, echelon-c]
