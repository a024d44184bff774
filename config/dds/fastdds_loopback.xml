<?xml version="1.0" encoding="UTF-8" ?>
<!-- antiswing default Fast DDS profile: loopback only (docs/dds.md).
     Applied by every binary and test through FASTRTPS_DEFAULT_PROFILES_FILE
     (set by antiswing::bus when unset). Nothing leaves 127.0.0.1: no builtin transports,
     UDPv4 whitelisted to 127.0.0.1, shared memory, unicast discovery to 127.0.0.1 only. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>antiswing_udp_loopback</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
        <!-- Unicast discovery probes participant ids 0..31 on 127.0.0.1. -->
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
          <transport_id>antiswing_udp_loopback</transport_id>
        </userTransports>
        <builtin>
          <!-- A participant announces itself every 0.5 s (Fast DDS default: 3 s). A component
               restarted in a running graph (`antiswing restart`) was matched by the others only
               at their next periodic announcement, up to 3 s later (docs/dds.md, "Discovery"). -->
          <discovery_config>
            <leaseAnnouncement>
              <sec>0</sec>
              <nanosec>500000000</nanosec>
            </leaseAnnouncement>
          </discovery_config>
          <metatrafficUnicastLocatorList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </initialPeersList>
        </builtin>
        <defaultUnicastLocatorList>
          <locator>
            <udpv4>
              <address>127.0.0.1</address>
            </udpv4>
          </locator>
        </defaultUnicastLocatorList>
      </rtps>
    </participant>
  </profiles>
</dds>
