# A V so narrow that its first two followers stand in each other (2 x 4.95 x sin 5 deg = 0.86 m).
name: narrow-vee
pattern: {kind: vee, angle_deg: 175, spacing_m: 4.95}
