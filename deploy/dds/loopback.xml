<?xml version="1.0" encoding="UTF-8"?>
<!-- UDP on 127.0.0.1 only: the network path (fragmentation, socket buffers, retransmission) exercised on one host
     without sending anything beyond loopback. Discovery is unicast to the local participants' well-known ports
     (no multicast); maxInitialPeersRange is how many participant ids on the host are probed (ids are not reused
     within a process, so a test making many participants needs more than the default 4). -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>focusdepth_udp_lo</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
        <maxInitialPeersRange>64</maxInitialPeersRange>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="focusdepth_loopback">
      <rtps>
        <builtin>
          <!-- A dead participant is forgotten within ~2 s, as in local.xml (Fast DDS's default is 20 s). -->
          <discovery_config>
            <leaseDuration><sec>2</sec></leaseDuration>
            <leaseAnnouncement><nanosec>400000000</nanosec></leaseAnnouncement>
          </discovery_config>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
        </builtin>
        <defaultUnicastLocatorList>
          <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
        </defaultUnicastLocatorList>
        <userTransports>
          <transport_id>focusdepth_udp_lo</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <sendSocketBufferSize>4194304</sendSocketBufferSize>
        <listenSocketBufferSize>4194304</listenSocketBufferSize>
        <participantID>-1</participantID>
      </rtps>
    </participant>
  </profiles>
</dds>
