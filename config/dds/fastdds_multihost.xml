<?xml version="1.0" encoding="UTF-8" ?>
<!-- antiswing Fast DDS profile for a graph spread over several hosts (docs/dds.md).
     NEVER used by default: select it explicitly,
       FASTRTPS_DEFAULT_PROFILES_FILE=config/dds/fastdds_multihost.xml
     and edit the peer addresses below to the hosts of the graph (documentation-range
     placeholders 192.0.2.x here). Unicast discovery only, no multicast. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>antiswing_udp</transport_id>
        <type>UDPv4</type>
        <maxInitialPeersRange>32</maxInitialPeersRange>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>antiswing_shm</transport_id>
        <type>SHM</type>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="antiswing_participant" is_default_profile="true">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>antiswing_shm</transport_id>
          <transport_id>antiswing_udp</transport_id>
        </userTransports>
        <builtin>
          <!-- Announce every 0.5 s, as the loopback profile (docs/dds.md, "Discovery"). -->
          <discovery_config>
            <leaseAnnouncement>
              <sec>0</sec>
              <nanosec>500000000</nanosec>
            </leaseAnnouncement>
          </discovery_config>
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
            <locator><udpv4><address>192.0.2.10</address></udpv4></locator>
            <locator><udpv4><address>192.0.2.11</address></udpv4></locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
