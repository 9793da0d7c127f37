<?xml version="1.0" encoding="UTF-8"?>
<!-- Across ECUs: UDPv4 with 4 MB socket buffers (smaller ones push loopback/LAN latency to ~10 ms with heavy
     retransmission, docs/platform-notes.md) and a discovery server instead of multicast. The server runs as
       fast-discovery-server -i 0 -l <address> -p 11811
     and its address here is the single-host default; FOCUSDEPTH_DISCOVERY_SERVER=<ipv4>:<port> overrides it
     at start-up (DdsParticipant). The prefix is the one `-i 0` gives the server. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>focusdepth_udp</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="focusdepth_cross_host">
      <rtps>
        <builtin>
          <discovery_config>
            <discoveryProtocol>CLIENT</discoveryProtocol>
            <discoveryServersList>
              <RemoteServer prefix="44.53.00.5f.45.50.52.4f.53.49.4d.41">
                <metatrafficUnicastLocatorList>
                  <locator><udpv4><address>127.0.0.1</address><port>11811</port></udpv4></locator>
                </metatrafficUnicastLocatorList>
              </RemoteServer>
            </discoveryServersList>
            <!-- A process that died is forgotten within ~2 s (Fast DDS's default is 20 s), as in local.xml: until
                 then reliable writers keep serving its readers and a live focus worker can stall behind it. -->
            <leaseDuration><sec>2</sec></leaseDuration>
            <leaseAnnouncement><nanosec>400000000</nanosec></leaseAnnouncement>
          </discovery_config>
        </builtin>
        <userTransports>
          <transport_id>focusdepth_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <sendSocketBufferSize>4194304</sendSocketBufferSize>
        <listenSocketBufferSize>4194304</listenSocketBufferSize>
      </rtps>
    </participant>
  </profiles>
</dds>
