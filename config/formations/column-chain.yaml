# Column as a chain: each follower 3.5 m straight behind the robot ahead.
name: column-chain
description: single file, each robot 3.5 m behind the one ahead
slots:
  - {reference: previous, distance_m: 3.5, angle_deg: 180}
  - {reference: previous, distance_m: 3.5, angle_deg: 180}
  - {reference: previous, distance_m: 3.5, angle_deg: 180}
  - {reference: previous, distance_m: 3.5, angle_deg: 180}
  - {reference: previous, distance_m: 3.5, angle_deg: 180}
  - {reference: previous, distance_m: 3.5, angle_deg: 180}
  - {reference: previous, distance_m: 3.5, angle_deg: 180}
