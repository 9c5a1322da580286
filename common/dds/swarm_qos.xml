<?xml version="1.0" encoding="UTF-8" ?>
<!-- QoS of every swarm-dvf DDS endpoint; explained in docs/dds.md. Loaded explicitly by each process
     (never as a default profile); profile names are in include/swarm/dds/topics.hpp. Transports and
     discovery are set in code (common/dds/src/node.cpp) because they depend on the run's options. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <!-- The Discovery Server (`swarm run` starts /usr/bin/fast-discovery-server -x FILE@swarm.discovery_server):
         every client's discovery traffic goes through its one socket, and the 212 KB default receive
         buffer overflowed at 100 agents (docs/dds.md, Scale). Address, port and id come from its command line. -->
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>swarm.discovery_server.udp</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="swarm.discovery_server">
      <rtps>
        <userTransports><transport_id>swarm.discovery_server.udp</transport_id></userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin><discovery_config><discoveryProtocol>SERVER</discoveryProtocol></discovery_config></builtin>
      </rtps>
    </participant>
    <!-- Beacons: the newest state of each robot is all that matters, so best effort, keep last 1. No
         deadline and no liveliness: the monitor notices a robot that stops sending by its own clock
         (--lost-after-ms), and the writer's deadline timer and liveliness messages cost the host 18 % of
         its CPU per beacon at 100 agents (docs/dds.md, Scale). Resource limits are explicit: the default of
         10 instances would silently drop all but 10 neighbours, and a process's writer of all beacons
         carries one instance per robot it hosts (at most 1000). -->
    <data_writer profile_name="swarm.beacon.writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>1000</max_samples>
          <max_instances>1000</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
          <allocated_samples>1</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      </qos>
    </data_writer>
    <!-- Beacon readers (an agent's of its 3 x 3 cells, the monitor's of all beacons) keep the last 4 per
         robot, so that two beacons arriving between two takes are both counted (only the newest is used);
         a sequence gap is then a real loss. -->
    <data_reader profile_name="swarm.beacon.reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>4</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>400000</max_samples>
          <max_instances>100000</max_instances>
          <max_samples_per_instance>4</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_reader>

    <!-- The area, the run control and id assignments: every reader must get the current value,
         also one that joins late, so reliable and transient local, keep last 1 per instance. -->
    <data_writer profile_name="swarm.state.writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>100000</max_samples>
          <max_instances>100000</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      </qos>
      <times>
        <heartbeatPeriod><nanosec>100000000</nanosec></heartbeatPeriod>
      </times>
    </data_writer>
    <!-- Keep all, not last 1: a reader's history is per instance, not per writer, so with keep last 1 a
         foreign participant's sample of the same instance (run_key 0, a tile id) replaced the world's
         before it was taken, and refusing the foreign one (docs/dds.md) left the reader with neither: a
         STOPPED from a stranger kept a whole swarm waiting for a start it never saw. With keep all, a
         flood fills the 16 places of an instance and further samples are refused until the process takes
         them (at least every 100 ms), so the world's reliable writer repeats its sample until it is in. -->
    <data_reader profile_name="swarm.state.reader">
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <!-- 20000 instances: a 4096 x 4096 map has 16384 tiles; Fast DDS wants max_samples to cover
             instances x samples per instance. -->
        <resourceLimitsQos>
          <max_samples>320000</max_samples>
          <max_instances>20000</max_instances>
          <max_samples_per_instance>16</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_reader>

    <!-- Telemetry and join requests: reliable so none is lost, volatile (only the live ones count). -->
    <data_writer profile_name="swarm.event.writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>4</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      </qos>
    </data_writer>
    <data_reader profile_name="swarm.event.reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>4</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>400000</max_samples>
          <max_instances>100000</max_instances>
          <max_samples_per_instance>4</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_reader>
  </profiles>
</dds>
