<?xml version="1.0" encoding="UTF-8"?>
<!-- Tandem Fast DDS profile (SECURE: DDS-Security, see the end of the file; a template: make_profiles.sh with the options secure DIR and role ROLE fills in the paths): SEVERAL HOSTS, UDPv4 unicast only, initial peers, no multicast.
     Use: TANDEM_DDS_PROFILE=FILE, or the option dds-profile of every tandem-* process.
     - Discovery: each participant announces itself to the initial peers (one locator per host; without a
       port Fast DDS tries the unicast discovery ports of participant ids 0..maxInitialPeersRange-1 of the
       domain: 7400 + 250 * domain + 10 + 2 * id). Multicast is never used: the metatraffic unicast locator
       below replaces the default multicast one, so networks that block multicast work too.
     - UDPv4 only (builtin transports off): no shared memory, even between two processes of one host.
     - Lease 1.0 s, announcement every 0.25 s: a crashed peer is noticed within 2 s (default: 20 s).
     The peers list between the PEERS markers is a template: deploy/dds/make_profiles.sh unicast
     with a hosts file writes one locator per host address. As is, it works on this host only. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>tandem_udp</transport_id>
        <type>UDPv4</type>
        <!-- Initial peers without a port: participant ids 0..3 of each host. A participant with a higher id
             (a fifth process on one host) is still found: it announces itself to the others. -->
        <maxInitialPeersRange>4</maxInitialPeersRange>
        <sendBufferSize>1048576</sendBufferSize>
        <receiveBufferSize>1048576</receiveBufferSize>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="tandem_participant" is_default_profile="true">
      <rtps>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>1</sec><nanosec>0</nanosec></leaseDuration>
            <leaseAnnouncement><sec>0</sec><nanosec>250000000</nanosec></leaseAnnouncement>
          </discovery_config>
          <!-- A unicast metatraffic locator on every interface, port chosen by participant id:
               setting it removes the default multicast discovery locator. -->
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>0.0.0.0</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <!-- PEERS begin -->
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
            <!-- PEERS end -->
          </initialPeersList>
        </builtin>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>tandem_udp</transport_id>
        </userTransports>
        <!-- DDS-Security: PKI-DH authentication, Access-Permissions, AES-GCM-GMAC encryption.
             Files made by deploy/security/make_security.sh; governance and permissions are signed. -->
        <propertiesPolicy>
          <properties>
            <property><name>dds.sec.auth.plugin</name><value>builtin.PKI-DH</value></property>
            <property><name>dds.sec.auth.builtin.PKI-DH.identity_ca</name><value>file://@SECURITY_DIR@/identity_ca.pem</value></property>
            <property><name>dds.sec.auth.builtin.PKI-DH.identity_certificate</name><value>file://@SECURITY_DIR@/@ROLE@/cert.pem</value></property>
            <property><name>dds.sec.auth.builtin.PKI-DH.private_key</name><value>file://@SECURITY_DIR@/@ROLE@/key.pem</value></property>
            <property><name>dds.sec.access.plugin</name><value>builtin.Access-Permissions</value></property>
            <property><name>dds.sec.access.builtin.Access-Permissions.permissions_ca</name><value>file://@SECURITY_DIR@/permissions_ca.pem</value></property>
            <property><name>dds.sec.access.builtin.Access-Permissions.governance</name><value>file://@SECURITY_DIR@/governance.p7s</value></property>
            <property><name>dds.sec.access.builtin.Access-Permissions.permissions</name><value>file://@SECURITY_DIR@/@ROLE@/permissions.p7s</value></property>
            <property><name>dds.sec.crypto.plugin</name><value>builtin.AES-GCM-GMAC</value></property>
          </properties>
        </propertiesPolicy>
      </rtps>
    </participant>
  </profiles>
</dds>
