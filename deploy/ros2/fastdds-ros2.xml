<?xml version="1.0" encoding="UTF-8" ?>
<!-- For ROS 2 nodes on Fast DDS (rmw_fastrtps_cpp, ROS 2's default) beside an echelon fleet on
     this machine: loopback only, unicast discovery to 127.0.0.1 like echelon's own participants
     (deploy/qos/loopback.xml), which send no multicast.
       FASTRTPS_DEFAULT_PROFILES_FILE=$PWD/deploy/ros2/fastdds-ros2.xml
     Not tested here (Debian 12 has no ROS 2); the Cyclone file beside it is (docs/ros2.md). -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>ros2_loopback_udp</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList><address>127.0.0.1</address></interfaceWhiteList>
        <maxInitialPeersRange>100</maxInitialPeersRange>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="ros2_beside_echelon" is_default_profile="true">
      <rtps>
        <userTransports><transport_id>ros2_loopback_udp</transport_id></userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
