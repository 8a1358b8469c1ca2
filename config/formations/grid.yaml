# A grid for large fleets: rows of four behind the leader, 3.5 m apart, centred on its track
# (a short last row too). Any number of followers: the slots are made for the fleet.
name: grid
description: rows of four behind the leader, 3.5 m apart, for any number of followers
pattern: {kind: grid, columns: 4, spacing_m: 3.5}
