<?xml version="1.0" encoding="UTF-8"?>
<!-- Single host: every sample goes over shared memory (bounded types may use data sharing on top), discovery too.
     No UDP transport at all, so nothing leaves the machine. The default 512 KB segment caps 300 KB samples at a
     few hundred per second (docs/platform-notes.md). 128 MB, not the 16 MB a reliable burst of 1.3 MB frames needs: the
     port of a killed reader keeps the frames queued for it pinned in the writer's segment until its participant
     lease runs out, and with 16 MB the frames to the surviving focus worker then stopped for good (measured:
     test_pipeline_worker_killed after test_pipeline_depth failed 3 of 8 runs at 16 MB, 0 of 12 at 128 MB).
     tmpfs backs the segment: only the pages a process touches take memory. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>focusdepth_shm</transport_id>
        <type>SHM</type>
        <segment_size>134217728</segment_size>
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
