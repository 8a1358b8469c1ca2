# Single file of any length, each robot 3.5 m behind the one ahead (column-chain without its
# seven-slot limit).
name: chain
description: single file, each robot 3.5 m behind the one ahead, for any number of followers
pattern: {kind: chain, spacing_m: 3.5}
