<?xml version="1.0" encoding="UTF-8" ?>
<!-- Cyclone DDS (rmw_cyclonedds_cpp, or any Cyclone program) on this machine's loopback, finding
     echelon's participants as they find each other: no multicast, unicast discovery to 127.0.0.1
     over the participant indices echelon's profile probes (deploy/qos/loopback.xml).
       CYCLONEDDS_URI=file://$PWD/deploy/ros2/cyclonedds.xml
     tests/integration/ros2_bridge.sh reads the bridge with exactly this file. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces><NetworkInterface name="lo"/></Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>99</MaxAutoParticipantIndex>
      <Peers><Peer address="127.0.0.1"/></Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
