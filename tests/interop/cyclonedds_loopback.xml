<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS on loopback only, the counterpart of deploy/dds/loopback.xml (Fast DDS over UDP on 127.0.0.1):
     the lo interface, no multicast, unicast discovery to the participant indices on 127.0.0.1 (Fast DDS's
     well-known ports follow the same RTPS port mapping, so each side finds the other), 4 MB socket buffers as the
     Fast DDS side has (docs/platform-notes.md: smaller ones make loopback retransmit heavily). Use with
     CYCLONEDDS_URI=file://<this file>. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>63</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
    <Internal>
      <SocketReceiveBufferSize min="4MB"/>
      <SocketSendBufferSize min="4MB"/>
    </Internal>
  </Domain>
</CycloneDDS>
