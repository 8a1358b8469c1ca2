# Column (Fig. 21): every follower keeps a constant distance and angle to the leader, as the
# paper's Section 4 describes (a star); column-chain is the chain alternative.
name: column
description: single file, every robot placed relative to the leader
slots:
  - {reference: leader, distance_m: 3.5, angle_deg: 180}
  - {reference: leader, distance_m: 7.0, angle_deg: 180}
  - {reference: leader, distance_m: 10.5, angle_deg: 180}
  - {reference: leader, distance_m: 14.0, angle_deg: 180}
  - {reference: leader, distance_m: 17.5, angle_deg: 180}
  - {reference: leader, distance_m: 21.0, angle_deg: 180}
  - {reference: leader, distance_m: 24.5, angle_deg: 180}
