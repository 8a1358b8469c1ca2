# A pattern that must be refused (tests/CMakeLists.txt): every problem named.
name: bad-grid
pattern: {kind: grid, columns: 0, spacing_m: -1, angle_deg: 135}
