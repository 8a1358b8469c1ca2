# The wedge of any size: two arms opening backward at 135 degrees from the leader's heading,
# 4.95 m between neighbours along an arm (the wedge's spacing), left first.
name: vee
description: a V opening backward, the leader at its apex, for any number of followers
pattern: {kind: vee, angle_deg: 135, spacing_m: 4.95}
