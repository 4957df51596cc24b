<?xml version="1.0" encoding="UTF-8"?>
<!-- Tandem Fast DDS profile: ONE HOST, shared memory only.
     Use: TANDEM_DDS_PROFILE=FILE, or the option dds-profile of every tandem-* process
     (XML comments cannot hold a double dash).
     - Builtin transports off: they would send every sample over shared memory AND UDP.
     - Lease 1.0 s, announcement every 0.25 s: a crashed peer is noticed within 2 s (default: 20 s).
     - Discovery over shared memory too (multicast/UDP unused): processes in other network namespaces or
       on other hosts are never seen. For several hosts use unicast.xml or discovery_server.xml.
     Made to be edited by hand; make_profiles.sh copies it unchanged (the secure variant adds security). -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>tandem_shm</transport_id>
        <type>SHM</type>
        <!-- 2 MB per participant: room for a burst of cable-state samples (<= 257 nodes, ~4.2 kB each). -->
        <segment_size>2097152</segment_size>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="tandem_participant" is_default_profile="true">
      <rtps>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>1</sec><nanosec>0</nanosec></leaseDuration>
            <leaseAnnouncement><sec>0</sec><nanosec>250000000</nanosec></leaseAnnouncement>
          </discovery_config>
        </builtin>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>tandem_shm</transport_id>
        </userTransports>
      </rtps>
    </participant>
  </profiles>
</dds>
