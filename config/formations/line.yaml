# Line abreast: followers alternately left and right of the leader, 3.5 m apart.
name: line
description: side by side with the leader, alternating left and right
slots:
  - {reference: leader, distance_m: 3.5, angle_deg: 90}
  - {reference: leader, distance_m: 3.5, angle_deg: -90}
  - {reference: leader, distance_m: 7.0, angle_deg: 90}
  - {reference: leader, distance_m: 7.0, angle_deg: -90}
  - {reference: leader, distance_m: 10.5, angle_deg: 90}
  - {reference: leader, distance_m: 10.5, angle_deg: -90}
