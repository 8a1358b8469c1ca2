# Wedge (a V behind the leader): rows 3.5 m back and 3.5 m apart sideways.
name: wedge
description: a V opening backward, the leader at its apex
slots:
  - {reference: leader, distance_m: 4.95, angle_deg: 135}
  - {reference: leader, distance_m: 4.95, angle_deg: -135}
  - {reference: leader, distance_m: 9.90, angle_deg: 135}
  - {reference: leader, distance_m: 9.90, angle_deg: -135}
  - {reference: leader, distance_m: 14.85, angle_deg: 135}
  - {reference: leader, distance_m: 14.85, angle_deg: -135}
