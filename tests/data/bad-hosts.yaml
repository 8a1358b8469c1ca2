discovery: mesh
colour: blue
hosts:
  a: {address: 10.77.0.300, services: [sim, recorder, physics]}
  b: {address: 10.77.0.2, robots: [0, 7, 1]}
  c: {address: 10.77.0.3, services: [sim], robots: [1, 2], exec: ip netns exec c}
discovery_port: 99999
