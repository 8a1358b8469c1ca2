# A pattern whose robots would stand in each other: 1.5 m apart, the robots 2 m long.
name: close
pattern: {kind: chain, spacing_m: 1.5}
