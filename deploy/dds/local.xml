<?xml version="1.0" encoding="UTF-8"?>
<!-- Single host: every sample goes over shared memory (bounded types may use data sharing on top), discovery too.
     No UDP transport at all, so nothing leaves the machine. The 16 MB segment holds a reliable burst of 1.3 MB
     frames; the default 512 KB segment caps 300 KB samples at a few hundred per second (platform notes). -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>focusdepth_shm</transport_id>
        <type>SHM</type>
        <segment_size>16777216</segment_size>
        <port_queue_capacity>1024</port_queue_capacity>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="focusdepth_local">
      <rtps>
        <!-- A killed process's participant must be forgotten within ~2 s, not Fast DDS's default 20 s: until then
             reliable writers keep retransmitting to its readers and a live focus worker can stall behind it. -->
        <builtin>
          <discovery_config>
            <leaseDuration><sec>2</sec></leaseDuration>
            <leaseAnnouncement><nanosec>400000000</nanosec></leaseAnnouncement>
          </discovery_config>
        </builtin>
        <userTransports>
          <transport_id>focusdepth_shm</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>
  </profiles>
</dds>
