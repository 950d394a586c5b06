<?xml version="1.0" encoding="UTF-8"?>
<!--
  DDS profiles of the ERC swarm runtime (Fast DDS 2.9.1 XML syntax). See README.md beside this file.

  erc_loopback (default profile): one host, UDPv4 on 127.0.0.1 only, no multicast, no SHM.
  erc_shm: shared-memory transport only (comparison; same host only).
  lockstep_writer / lockstep_reader: RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 32 (writer) and 8 (reader).
  control_writer: as lockstep_writer, with a faster repair (world status, live faults, link reports).
  realtime_writer / realtime_reader, monitor_reader: BEST_EFFORT, VOLATILE, KEEP_LAST 1.
  The reader profiles keep their samples' payloads in DYNAMIC_REUSABLE memory (allocated as samples
  come, at their size); the writers keep the default, which started a swarm sooner. Measured in
  README.md beside this file.
  Every endpoint profile turns data sharing OFF: with the default (AUTOMATIC) 2.9 shares memory
  through /dev/shm/fast_datasharing_* files for plain types, and a crashed process leaves them behind.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <!-- UDPv4 bound to the loopback interface only. -->
      <transport_descriptor>
        <transport_id>erc_udp_loopback</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
        <!-- Initial peers 127.0.0.1 expand to the metatraffic unicast ports of participant ids
             0..N-1 of the domain (7410 + 250*domain + 2*id). The runtime's programs set N in code
             (the swarm's port slots; a tool's all 120: README.md beside this file); 120 is for
             other programs, and keeps every port of domain d below the ports of domain d+1. -->
        <maxInitialPeersRange>120</maxInitialPeersRange>
        <!-- Bursts (60 robots answering one step) overflow the 208 KiB default; the kernel caps this
             at net.core.rmem_max for non-root processes. -->
        <receiveBufferSize>4194304</receiveBufferSize>
      </transport_descriptor>
      <!-- Shared memory only (erc_shm). -->
      <transport_descriptor>
        <transport_id>erc_shm_transport</transport_id>
        <type>SHM</type>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="erc_loopback" is_default_profile="true">
      <rtps>
        <name>erc_loopback</name>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>erc_udp_loopback</transport_id>
        </userTransports>
        <defaultUnicastLocatorList>
          <locator>
            <udpv4>
              <address>127.0.0.1</address>
            </udpv4>
          </locator>
        </defaultUnicastLocatorList>
        <builtin>
          <!-- No writer liveliness protocol: nothing here uses DDS liveliness (a lost peer is found
               by its missing states and by the participant lease), and its two reliable endpoints
               per participant are matched with every other participant. At start-up a reader
               matched before the writer's side has matched it repeats its first ACKNACK until it
               hears a heartbeat; with the Discovery Server at 100 robots those were 8,600 datagrams
               a second (tools/bench/discovery_capture.sh). -->
          <use_WriterLivelinessProtocol>false</use_WriterLivelinessProtocol>
          <!-- Discovery speed comes from the initial announcements and from the immediate reply a
               participant sends to a newcomer (a late joiner matches in ~13 ms); the periodic
               announcement keeps the lease alive, and it is how peers that dropped each other
               find each other again: a crashed peer is dropped after the lease (~10 s), a cleanly
               deleted one at once, and so are the peers across a partition longer than the lease,
               which then rediscover at the first announcement after the heal (every second: within
               1 s; at 2 s a heal waited up to 2 s). Each announcement is maxInitialPeersRange
               datagrams. -->
          <discovery_config>
            <leaseDuration>
              <sec>10</sec>
            </leaseDuration>
            <leaseAnnouncement>
              <sec>1</sec>
            </leaseAnnouncement>
            <initialAnnouncements>
              <count>5</count>
              <period>
                <nanosec>100000000</nanosec>
              </period>
            </initialAnnouncements>
            <!-- Discovery server clients only (set in code, --discovery server): how often a
                 client announces itself again to servers that have not answered (Fast DDS's
                 default 450 ms; the servers keep it, common/dds/dds_node.cpp says why). The
                 5-robot start took 0.93 s at 450 ms and 0.19 s at 50. Idle once answered. -->
            <clientAnnouncementPeriod>
              <nanosec>50000000</nanosec>
            </clientAnnouncementPeriod>
          </discovery_config>
          <avoid_builtin_multicast>true</avoid_builtin_multicast>
          <!-- Only a unicast metatraffic locator: no multicast socket is opened and nothing is sent
               to 239.255.0.1. The port is filled in from domain and participant id. -->
          <metatrafficUnicastLocatorList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </metatrafficUnicastLocatorList>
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

    <participant profile_name="erc_shm">
      <rtps>
        <name>erc_shm</name>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>erc_shm_transport</transport_id>
        </userTransports>
        <builtin>
          <use_WriterLivelinessProtocol>false</use_WriterLivelinessProtocol>
          <discovery_config>
            <leaseDuration>
              <sec>10</sec>
            </leaseDuration>
            <leaseAnnouncement>
              <sec>1</sec>
            </leaseAnnouncement>
            <initialAnnouncements>
              <count>5</count>
              <period>
                <nanosec>100000000</nanosec>
              </period>
            </initialAnnouncements>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <data_writer profile_name="lockstep_writer">
      <topic>
        <!-- 32, not 8: a reliable reader acknowledges only when it hears a heartbeat, and
             Fast DDS 2.9.1 adds a heartbeat to a sample once its writer's history has dropped
             a sample that not every reader acknowledged (StatefulWriter::
             send_heartbeat_piggyback_nts_), so a writer of one sample a step sent a heartbeat
             every 8 steps, each answered by every reader. At 32: 971 heartbeats and 964
             ACKNACKs in a published-pentagon run instead of 3,005 and 2,996. -->
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>32</depth>
        </historyQos>
        <!-- One instance per robot: Fast DDS keeps only 10 instances by default, so a
             reader of a keyed topic would drop robots beyond the tenth. -->
        <resourceLimitsQos>
          <max_samples>32768</max_samples>
          <max_instances>1024</max_instances>
          <max_samples_per_instance>32</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
      </qos>
      <!-- Loss repair, not the loss-free path: a lost sample in a lockstep exchange waits for the
           next periodic heartbeat (the default 3 s); 250 ms keeps a repair within a quarter of a
           second. Readers acknowledge only when they hear a heartbeat, so every writer with new
           samples sends one each period to each reader and each answers: in a 100-robot step of
           about 50 ms, at 100 ms that was a heartbeat and an acknowledgement every other step on
           every reliable pair. At 250 ms whole open-100 runs (one server, 3 m range) took 32-45 ms
           a step instead of 40-60 ms (6 interleaved pairs, faster in 5), and the 5-robot paper run
           was as fast (0.59-0.67 s against 0.66-0.70 s, 3 pairs of 5). At 10 ms a 50-robot
           lockstep step took 0.88 s instead of 0.19 s at 100 ms (open-50, 60 steps).
           NACK suppression 50 ms: Fast DDS 2.9.1 restarts a reader's suppression timer for every
           sample it sends that reader, and an idle timer's restart wakes the participant's event
           thread; at 0 it fired at once, so every sample to every reader woke that thread. At 50 ms
           a step of the paper's 5-robot run has a third fewer context switches (about 70 instead
           of 103) and is about 10 % faster; a NACK for a sample sent within the window waits for
           the next heartbeat (a repair then takes up to about 150 ms). -->
      <times>
        <initialHeartbeatDelay>
          <nanosec>1000000</nanosec>
        </initialHeartbeatDelay>
        <heartbeatPeriod>
          <nanosec>250000000</nanosec>
        </heartbeatPeriod>
        <nackResponseDelay>
          <sec>0</sec>
        </nackResponseDelay>
        <nackSupressionDuration>
          <nanosec>50000000</nanosec>
        </nackSupressionDuration>
      </times>
    </data_writer>

    <data_writer profile_name="control_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>8</depth>
        </historyQos>
        <!-- One instance per robot: Fast DDS keeps only 10 instances by default, so a
             reader of a keyed topic would drop robots beyond the tenth. -->
        <resourceLimitsQos>
          <max_samples>8192</max_samples>
          <max_instances>1024</max_instances>
          <max_samples_per_instance>8</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
      </qos>
      <!-- The low-rate control topics (world status, live faults, link reports): as lockstep_writer,
           but a lost or early sample (one sent before the reader had matched this writer) is
           repaired within 10 ms; their few samples cost no load. -->
      <times>
        <initialHeartbeatDelay>
          <nanosec>1000000</nanosec>
        </initialHeartbeatDelay>
        <heartbeatPeriod>
          <nanosec>10000000</nanosec>
        </heartbeatPeriod>
        <nackResponseDelay>
          <sec>0</sec>
        </nackResponseDelay>
        <nackSupressionDuration>
          <sec>0</sec>
        </nackSupressionDuration>
      </times>
    </data_writer>

    <!-- erc-rogue (a test tool): every forged sample must reach every reader, so that the
         receivers' counts of refused samples can be compared with what was sent. Keeps all
         until acknowledged, repaired within 10 ms; TRANSIENT_LOCAL, as the lockstep readers
         match no writer that offers less. -->
    <data_writer profile_name="rogue_writer">
      <topic>
        <historyQos>
          <kind>KEEP_ALL</kind>
        </historyQos>
        <!-- Fast DDS wants max_samples >= max_instances * max_samples_per_instance: a rogue
             speaks for at most 8 robot ids per topic. -->
        <resourceLimitsQos>
          <max_samples>4096</max_samples>
          <max_instances>8</max_instances>
          <max_samples_per_instance>512</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time>
            <sec>5</sec>
          </max_blocking_time>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
      </qos>
      <times>
        <heartbeatPeriod>
          <nanosec>10000000</nanosec>
        </heartbeatPeriod>
        <nackResponseDelay>
          <sec>0</sec>
        </nackResponseDelay>
        <nackSupressionDuration>
          <sec>0</sec>
        </nackSupressionDuration>
      </times>
    </data_writer>

    <data_reader profile_name="lockstep_reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>8</depth>
        </historyQos>
        <!-- One instance per robot: Fast DDS keeps only 10 instances by default, so a
             reader of a keyed topic would drop robots beyond the tenth. -->
        <resourceLimitsQos>
          <max_samples>8192</max_samples>
          <max_instances>1024</max_instances>
          <max_samples_per_instance>8</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
      </qos>
      <!-- Initial ACKNACK after 50 ms. Fast DDS 2.9.1 repeats a reader's first ACKNACK to a writer
           at this interval, without backing off, until it hears a heartbeat from that writer
           (WriterProxy::perform_initial_ack_nack), and the writer ignores it until it has matched
           the reader itself; when it does, it sends the reader a heartbeat at once
           (StatefulWriter::matched_reader_add). So the repeats help only when that heartbeat is
           lost, and they cost in a large swarm's start, where many pairs wait seconds for the
           writer's side of discovery: at 1 ms, 50 robots with the Discovery Server took 8.9-10.3 s
           to start (2.5-3.5 s at 50 ms). When the states were reliable too, the 9,900 state pairs
           of 100 robots that all hear each other sent 35,000 of these a second and never started
           (1 s helped: 9.2-9.7 s); the states are best-effort now (lockstep_state_*), the reliable
           pairs are a few per robot, and at 50 ms the same 100 robots start in 8.5 s (median of
           5) while no start of the 5-robot paper run waits for a writer's periodic heartbeat (at
           1 s, 1 in 8 took 0.33 s instead of 0.08 s). -->
      <times>
        <initialAcknackDelay>
          <nanosec>50000000</nanosec>
        </initialAcknackDelay>
        <heartbeatResponseDelay>
          <sec>0</sec>
        </heartbeatResponseDelay>
      </times>
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
    </data_reader>

    <data_writer profile_name="realtime_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
        <!-- One instance per robot: Fast DDS keeps only 10 instances by default, so a
             reader of a keyed topic would drop robots beyond the tenth. -->
        <resourceLimitsQos>
          <max_samples>1024</max_samples>
          <max_instances>1024</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>BEST_EFFORT</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
      </qos>
    </data_writer>

    <data_reader profile_name="realtime_reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
        <!-- One instance per robot: Fast DDS keeps only 10 instances by default, so a
             reader of a keyed topic would drop robots beyond the tenth. -->
        <resourceLimitsQos>
          <max_samples>1024</max_samples>
          <max_instances>1024</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>BEST_EFFORT</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
      </qos>
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
    </data_reader>
    <!-- A lockstep robot's state: best-effort as in realtime. The writer repeats its newest state
         while a peer may still wait for it (agent/state_repeat.h) instead of heartbeats and
         acknowledgements on every pair: with every robot hearing every robot those were more
         than half of a 100-robot swarm's datagrams (docs/benchmarks.md). -->
    <data_writer profile_name="lockstep_state_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
        <!-- One instance per robot: Fast DDS keeps only 10 instances by default, so a
             reader of a keyed topic would drop robots beyond the tenth. -->
        <resourceLimitsQos>
          <max_samples>1024</max_samples>
          <max_instances>1024</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>BEST_EFFORT</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
      </qos>
    </data_writer>
    <data_reader profile_name="lockstep_state_reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
        <!-- One instance per robot: Fast DDS keeps only 10 instances by default, so a
             reader of a keyed topic would drop robots beyond the tenth. -->
        <resourceLimitsQos>
          <max_samples>1024</max_samples>
          <max_instances>1024</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>BEST_EFFORT</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
      </qos>
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
    </data_reader>

    <data_reader profile_name="monitor_reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
        <!-- One instance per robot: Fast DDS keeps only 10 instances by default, so a
             reader of a keyed topic would drop robots beyond the tenth. -->
        <resourceLimitsQos>
          <max_samples>1024</max_samples>
          <max_instances>1024</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>BEST_EFFORT</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
      </qos>
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
    </data_reader>
  </profiles>
</dds>
