<?xml version="1.0" encoding="UTF-8"?>
<!-- Tandem Fast DDS profile: SEVERAL HOSTS through a DISCOVERY SERVER, UDPv4 unicast only.
     Start the server first, on a host every participant can reach (package fastdds-tools):
         fast-discovery-server -i 0 -l SERVER_ADDRESS -p 11811
     then every process with TANDEM_DDS_PROFILE=FILE, or the option dds-profile.
     - Each participant is a discovery CLIENT of server 0 (GUID prefix 44.53.00.5f.45.50.52.4f.53.49.4d.41,
       the prefix fast-discovery-server uses for "-i 0"); the server tells each client about the others,
       then data flows directly between the participants (the server carries no user data).
     - No multicast, no initial peers: only the server's address has to be known.
     - UDPv4 only (builtin transports off).
     - Lease 1.0 s, announcement every 0.25 s (a lost peer is noticed within 2 s), the client pings the
       server every 0.4 s until it answers.
     The servers between the SERVERS markers are a template: deploy/dds/make_profiles.sh
     discovery_server writes one RemoteServer per discovery_server line of the hosts file (the Nth line is
     server id N, GUID prefix 44.53.0N.5f...). With two servers or more a client stays served when one of them
     dies: a server that dies during discovery leaves endpoints unmatched even once it is restarted
     (docs/DEPLOY.md, section 4).
     As is, it expects the server on this host (127.0.0.1:11811). -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>tandem_udp</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>1048576</sendBufferSize>
        <receiveBufferSize>1048576</receiveBufferSize>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="tandem_participant" is_default_profile="true">
      <rtps>
        <builtin>
          <discovery_config>
            <discoveryProtocol>CLIENT</discoveryProtocol>
            <discoveryServersList>
              <!-- SERVERS begin -->
              <RemoteServer prefix="44.53.00.5f.45.50.52.4f.53.49.4d.41">
                <metatrafficUnicastLocatorList>
                  <locator><udpv4><address>127.0.0.1</address><port>11811</port></udpv4></locator>
                </metatrafficUnicastLocatorList>
              </RemoteServer>
              <!-- SERVERS end -->
            </discoveryServersList>
            <clientAnnouncementPeriod><sec>0</sec><nanosec>400000000</nanosec></clientAnnouncementPeriod>
            <leaseDuration><sec>1</sec><nanosec>0</nanosec></leaseDuration>
            <leaseAnnouncement><sec>0</sec><nanosec>250000000</nanosec></leaseAnnouncement>
          </discovery_config>
        </builtin>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>tandem_udp</transport_id>
        </userTransports>
      </rtps>
    </participant>
  </profiles>
</dds>
