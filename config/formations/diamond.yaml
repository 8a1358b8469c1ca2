# Diamond: two robots abreast 3.5 m behind the leader and 3.5 m either side, one 7 m behind;
# further followers continue as a column behind the last one.
name: diamond
description: leader at the front, two on the flanks, one at the back
slots:
  - {reference: leader, distance_m: 4.95, angle_deg: 135}
  - {reference: leader, distance_m: 4.95, angle_deg: -135}
  - {reference: leader, distance_m: 7.0, angle_deg: 180}
  - {reference: previous, distance_m: 3.5, angle_deg: 180}
  - {reference: previous, distance_m: 3.5, angle_deg: 180}
