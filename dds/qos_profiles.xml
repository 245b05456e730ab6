<?xml version="1.0" encoding="UTF-8" ?>
<!-- QoS profiles of the HPP emulator (SPEC R-D4). Code picks a profile by name
     (EndpointOptions::qos_profile); the same name is defined for writers and readers.
       hpp_lockstep     every data topic in lockstep mode: reliable, KEEP_ALL, nothing lost; the
                        writer blocks (flow control) when max_samples are unacknowledged.
       hpp_setpoint     references in real-time mode: reliable + transient-local, KEEP_LAST 1 per
                        key, so a restarted asset gets its last setpoint; deadline 1 s.
       hpp_measurement  measurements in real-time mode: reliable, KEEP_LAST 8, deadline 0.5 s.
       hpp_sensor       sensor-style alternative: best effort, KEEP_LAST 1, deadline 0.5 s.
       hpp_lifecycle    READY/START/DONE: reliable + transient-local, KEEP_LAST 1 per key.
     Writers send a heartbeat every 250 ms: the code disables heartbeat piggybacking (faster
     lockstep), so acknowledgments (wait_for_acknowledgments at the end of a run) follow the
     periodic heartbeat, whose default of 3 s would stall every shutdown; every heartbeat is
     answered by each matched reader, and at 50 ms these answers cost the 40-process reference
     plant about a fifth of its CPU in real time (measured: 106 -> 84 CPU-s per 60 s).
     NACK suppression 250 ms instead of 0: after each sample sent to a reliable remote reader Fast
     DDS 2.9 restarts that reader's nack-suppression timer, and with a zero duration that woke the
     participant's event thread once per sample sent (measured: 1.5 wake-ups of that thread per
     20 ms tick in an asset process, more than its main thread; 0.5 with 100 ms). A NACK within
     250 ms of a send is ignored; the next heartbeat repairs a loss (UDP only: shared memory
     loses nothing).
     Resource limits are raised everywhere: the default of 10 instances per reader would drop
     assets silently. Fast DDS requires max_samples >= max_instances * max_samples_per_instance. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <!-- Shared memory: every participant maps a segment of this size for what it sends. No
         process receives every topic any more (the record is written by the producers), so a
         node has a few samples in flight per tick: 2 MB is ample, where the 16 MB of a former
         recorder-fed layout cost every one of 40..126 processes page faults at start-up.
         UDP stays available for other hosts. -->
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>hpp_shm</transport_id>
        <type>SHM</type>
        <segment_size>2097152</segment_size>
        <port_queue_capacity>4096</port_queue_capacity>
        <!-- A process that opens a shared-memory port checks that its listener answers, and after
             this long without an answer takes the port for dead and creates it anew, cutting off
             the process still listening on the old one. The default of 1 s is shorter than the
             stalls of a starved process on a loaded 2-core machine: in one fresh-clone run of the
             main job (load average 40-90) the ESS plant stopped receiving the grid's meter
             samples at 337.46 s for good while the grid went on, and the run failed after the
             20 s lockstep grace. 20 s (the grace) instead: only a listener that is gone for as
             long as a lockstep run tolerates is replaced. -->
        <healthy_check_timeout_ms>20000</healthy_check_timeout_ms>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>hpp_udp</transport_id>
        <type>UDPv4</type>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="hpp_participant" is_default_profile="true">
      <rtps>
        <name>hpp_node</name>
        <userTransports>
          <transport_id>hpp_shm</transport_id>
          <transport_id>hpp_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <!-- No lease timer: under heavy CPU load announcements were starved, remote leases
             expired and Debian's Fast DDS 2.9.1 (assertions on) aborted in
             PDP.cpp check_remote_participant_liveliness. Nodes leave DDS explicitly (a
             participant deletion announces itself), and the launcher sees dead processes
             through waitpid, so liveliness by lease is not needed on one host. -->
        <!-- Unicast ports for up to 250 participants on one host. Each participant listens on
             two unicast ports (metatraffic, user data) derived from its participant id; every
             process counts ids from 0, so the k-th participant of a host finds its ports by
             trying k taken ones ("mutation"), 100 times by default. With the 120-asset plant's
             126 processes (nodes + discovery server) the last 26 to start found no free port
             (measured: no unicast UDP socket, no SHM port) and could not be reached: the grid
             saw 96 of its 120 frequency readers after the 124 s wait, with or without the
             discovery server. Participants beyond 120 in a domain use ports of the next
             domain's range (250 ports per domain); a port in use is skipped either way. -->
        <builtin>
          <mutation_tries>500</mutation_tries>
          <discovery_config>
            <leaseDuration><sec>DURATION_INFINITY</sec></leaseDuration>
            <leaseAnnouncement><sec>5</sec><nanosec>0</nanosec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <data_writer profile_name="hpp_lockstep">
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos>
          <max_samples>400000</max_samples>
          <max_instances>200</max_instances>
          <max_samples_per_instance>2000</max_samples_per_instance>
          <allocated_samples>200</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time><sec>10</sec><nanosec>0</nanosec></max_blocking_time>
        </reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <!-- Every heartbeat makes each matched reader answer with an ACKNACK (a wake-up on both
           sides): at 50 ms that was nearly one extra message per data sample. 250 ms keeps the
           unacknowledged backlog far below max_samples_per_instance at 10x real time. -->
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>250000000</nanosec></heartbeatPeriod>
        <nackSupressionDuration><sec>0</sec><nanosec>250000000</nanosec></nackSupressionDuration>
      </times>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="hpp_lockstep">
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos>
          <max_samples>400000</max_samples>
          <max_instances>200</max_instances>
          <max_samples_per_instance>2000</max_samples_per_instance>
          <allocated_samples>200</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <data_writer profile_name="hpp_setpoint">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>1000</max_samples>
          <max_instances>1000</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <deadline><period><sec>1</sec><nanosec>0</nanosec></period></deadline>
      </qos>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>250000000</nanosec></heartbeatPeriod>
        <nackSupressionDuration><sec>0</sec><nanosec>250000000</nanosec></nackSupressionDuration>
      </times>
    </data_writer>
    <data_reader profile_name="hpp_setpoint">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>1000</max_samples>
          <max_instances>1000</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <deadline><period><sec>1</sec><nanosec>0</nanosec></period></deadline>
      </qos>
    </data_reader>

    <data_writer profile_name="hpp_measurement">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>8000</max_samples>
          <max_instances>1000</max_instances>
          <max_samples_per_instance>8</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>500000000</nanosec></period></deadline>
      </qos>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>250000000</nanosec></heartbeatPeriod>
        <nackSupressionDuration><sec>0</sec><nanosec>250000000</nanosec></nackSupressionDuration>
      </times>
    </data_writer>
    <data_reader profile_name="hpp_measurement">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>8000</max_samples>
          <max_instances>1000</max_instances>
          <max_samples_per_instance>8</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>500000000</nanosec></period></deadline>
      </qos>
    </data_reader>

    <data_writer profile_name="hpp_sensor">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>1000</max_samples>
          <max_instances>1000</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>500000000</nanosec></period></deadline>
      </qos>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>250000000</nanosec></heartbeatPeriod>
        <nackSupressionDuration><sec>0</sec><nanosec>250000000</nanosec></nackSupressionDuration>
      </times>
    </data_writer>
    <data_reader profile_name="hpp_sensor">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>1000</max_samples>
          <max_instances>1000</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>500000000</nanosec></period></deadline>
      </qos>
    </data_reader>

    <!-- Diagnostics (ground truth, only for tools that subscribe: the record is written by the
         producers themselves): best effort, last sample, no deadline. -->
    <data_writer profile_name="hpp_diagnostics">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>1000</max_samples>
          <max_instances>1000</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_writer>
    <data_reader profile_name="hpp_diagnostics">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>1000</max_samples>
          <max_instances>1000</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_reader>

    <data_writer profile_name="hpp_lifecycle">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>1000</max_samples>
          <max_instances>1000</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>250000000</nanosec></heartbeatPeriod>
        <nackSupressionDuration><sec>0</sec><nanosec>250000000</nanosec></nackSupressionDuration>
      </times>
    </data_writer>
    <data_reader profile_name="hpp_lifecycle">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>1000</max_samples>
          <max_instances>1000</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_reader>
  </profiles>
</dds>
