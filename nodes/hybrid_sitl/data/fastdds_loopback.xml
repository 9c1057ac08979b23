<?xml version="1.0" encoding="UTF-8" ?>
<!-- hybrid-sitl: keep DDS on this machine. UDPv4 restricted to 127.0.0.1 plus shared memory,
     no builtin transports, unicast discovery through the loopback initial peer. Used by the
     launcher, the tests and `source ros2_ws/install/setup.bash` (FASTRTPS_DEFAULT_PROFILES_FILE). -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>hybrid_sitl_udp_loopback</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
        <maxInitialPeersRange>32</maxInitialPeersRange>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>hybrid_sitl_shm</transport_id>
        <type>SHM</type>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="hybrid_sitl_loopback" is_default_profile="true">
      <rtps>
        <userTransports>
          <transport_id>hybrid_sitl_shm</transport_id>
          <transport_id>hybrid_sitl_udp_loopback</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <initialPeersList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>
    <!-- Reliable writers announce new samples at once (heartbeat every 0.1 ms while samples are
         unacknowledged, piggy-backed on data), so Publisher.wait_for_all_acked, the lockstep
         fence for sporadic messages (nodes/lockstep.py), returns in about a round trip
         instead of the default 3 s heartbeat period. -->
    <data_writer profile_name="hybrid_sitl_writer" is_default_profile="true">
      <times>
        <heartbeatPeriod>
          <sec>0</sec>
          <nanosec>100000</nanosec>
        </heartbeatPeriod>
      </times>
    </data_writer>
    <data_reader profile_name="hybrid_sitl_reader" is_default_profile="true">
      <times>
        <heartbeatResponseDelay>
          <sec>0</sec>
          <nanosec>0</nanosec>
        </heartbeatResponseDelay>
      </times>
    </data_reader>
  </profiles>
</dds>
