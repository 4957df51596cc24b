<?xml version="1.0" encoding="UTF-8"?>
<!-- Tandem Fast DDS profile of the DISCOVERY SERVER process itself (not of a Tandem participant):
         fast-discovery-server -x FILE
     - Server id 0: GUID prefix 44.53.00.5f.45.50.52.4f.53.49.4d.41, as discovery_server.xml expects
       (make_profiles.sh server with id N: server N, prefix 44.53.0N.5f..., a client of servers 0 .. N-1 so that
       every server learns what the others know; between the PREFIX and PEERS markers).
     - Listens on the locator between the SERVER markers (make_profiles.sh server with the hosts file
       writes the address and port of its discovery_server line; as is: 127.0.0.1:11811).
     - UDPv4 only; lease 1.0 s, announcement every 0.25 s, so that clients notice a dead server within 2 s
       (data already flowing between participants keeps flowing without the server; only new
       discoveries need it).
     Equivalent without this file (default 20 s lease): fast-discovery-server -i 0 -l ADDRESS -p PORT -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>tandem_udp</transport_id>
        <type>UDPv4</type>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="tandem_discovery_server" is_default_profile="true">
      <rtps>
        <!-- PREFIX begin -->
        <prefix>44.53.00.5f.45.50.52.4f.53.49.4d.41</prefix>
        <!-- PREFIX end -->
        <builtin>
          <discovery_config>
            <discoveryProtocol>SERVER</discoveryProtocol>
            <!-- PEERS begin -->
            <!-- PEERS end -->
            <leaseDuration><sec>1</sec><nanosec>0</nanosec></leaseDuration>
            <leaseAnnouncement><sec>0</sec><nanosec>250000000</nanosec></leaseAnnouncement>
          </discovery_config>
          <metatrafficUnicastLocatorList>
            <!-- SERVER begin -->
            <locator><udpv4><address>127.0.0.1</address><port>11811</port></udpv4></locator>
            <!-- SERVER end -->
          </metatrafficUnicastLocatorList>
        </builtin>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>tandem_udp</transport_id>
        </userTransports>
      </rtps>
    </participant>
  </profiles>
</dds>
