# Column as a star: every follower keeps station on the leader itself.
name: column-star
description: single file, every robot placed relative to the leader
slots:
  - {reference: leader, distance_m: 3.5, angle_deg: 180}
  - {reference: leader, distance_m: 7.0, angle_deg: 180}
  - {reference: leader, distance_m: 10.5, angle_deg: 180}
  - {reference: leader, distance_m: 14.0, angle_deg: 180}
  - {reference: leader, distance_m: 17.5, angle_deg: 180}
  - {reference: leader, distance_m: 21.0, angle_deg: 180}
  - {reference: leader, distance_m: 24.5, angle_deg: 180}
