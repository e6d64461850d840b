<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Multi-host variant of profiles.xml (Fast DDS 2.9), UDPv4 only like it, written as a template:
  the marker below takes an interface whitelist (pin the stack to one interface), and the
  comment explains the discovery server. Used for containers on a bridge network, several
  hosts, network namespaces. Used by docker/compose.udp.yaml and tests/e2e/e2e_multihost.py.

  Differences from profiles.xml: none in the QoS; the participant's transport carries the
  marker below.
  * Interface whitelist: none here (all interfaces of the host / container / namespace). To
    pin the stack to one interface, add inside the transport descriptor, at the marker
    comment below:  <interfaceWhiteList><address>10.231.0.1</address></interfaceWhiteList>
    (the multi-host test generates one such copy per namespace from this file). Fast DDS 2.9
    does not expand environment variables in XML, so the address must be written literally.
  * Discovery: SIMPLE (multicast) as in profiles.xml. For a discovery server, set
    ROS_DISCOVERY_SERVER="IP:11811" in the clients' environment (fastdds discovery -i 0
    -l IP -p 11811 on the server host): it turns SIMPLE participants into CLIENTs of server 0.

  Every data_writer / data_reader profile below MUST stay identical to profiles.xml (checked by
  tests/deploy/check_deploy.py); edit profiles.xml first and copy the change here.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>

    <!--
      UDP-only transport. maxMessageSize stays the default (65500); sendBufferSize /
      receiveBufferSize 0 = the OS defaults.
    -->
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>uuv_udp</transport_id>
        <type>UDPv4</type>
        <!-- UUV_INTERFACE_WHITELIST -->
      </transport_descriptor>
    </transport_descriptors>

    <!--
      Participant: the same liveliness as profiles.xml (lease 3 s, announcement 1 s: a peer
      behind a cut link is dropped within ~3 s and rediscovered within ~1 s after the link
      returns), with UDPv4 as the only transport.
    -->
    <participant profile_name="uuv_participant" is_default_profile="true">
      <rtps>
        <name>uuv</name>
        <builtin>
          <discovery_config>
            <leaseDuration>
              <sec>3</sec>
              <nanosec>0</nanosec>
            </leaseDuration>
            <leaseAnnouncement>
              <sec>1</sec>
              <nanosec>0</nanosec>
            </leaseAnnouncement>
          </discovery_config>
        </builtin>
        <userTransports>
          <transport_id>uuv_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <!--
      QoS class "periodic": vehicle_state, depth_setpoint, thrust_command (100 Hz).
      * BEST_EFFORT: a retransmitted state/setpoint/command is already stale when it arrives
        (the next one is 10 ms behind); reliability would add heartbeat/ACK traffic and
        head-of-line latency for nothing. Loss is detected by the deadline instead.
      * VOLATILE: a late joiner must not act on an old sample.
      * Writer KEEP_LAST 1: only the newest sample matters. Reader KEEP_LAST 4: the control
        loop takes the latest, a logger can take_all a short burst without losing samples.
      * Deadline 25 ms on both sides (offered == requested is compatible).
      Note: a RELIABLE reader never matches these BEST_EFFORT writers; use the
      periodic_lockstep profiles on BOTH sides for lockstep simulation runs.
    -->
    <data_writer profile_name="periodic_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>32</max_samples>
          <max_instances>32</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
        <reliability>
          <kind>BEST_EFFORT</kind>
        </reliability>
        <deadline>
          <period>
            <sec>0</sec>
            <nanosec>25000000</nanosec>
          </period>
        </deadline>
      </qos>
    </data_writer>

    <data_reader profile_name="periodic_reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>8</depth><!-- the controller buffers the lead setpoints published ahead -->
        </historyQos>
        <resourceLimitsQos>
          <max_samples>256</max_samples>
          <max_instances>32</max_instances>
          <max_samples_per_instance>8</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
        <reliability>
          <kind>BEST_EFFORT</kind>
        </reliability>
        <deadline>
          <period>
            <sec>0</sec>
            <nanosec>25000000</nanosec>
          </period>
        </deadline>
      </qos>
    </data_reader>

    <!--
      QoS class "periodic_lockstep": the same periodic topics when the simulator runs in
      lockstep (it publishes state k and waits for the command answering k). No sample may be
      lost (a lost state or setpoint would make the run depend on the wall clock), so BOTH
      sides are RELIABLE + KEEP_ALL with bounded resource limits: a reader whose history is
      full (a monitor such as the planner or the recorder lagging behind) does not acknowledge
      further samples, the writer keeps them, and when the writer's own history is full its
      write() BLOCKS (back-pressure: the whole lockstep loop waits for the slowest reader)
      for up to max_blocking_time (60 s). A write that still times out is a stall, reported
      as such by the service (never a silent drop). The bounds also bound how far a monitor
      can lag: at most writer + reader per-instance limits (32 + 32 samples, i.e. 64 steps for
      vehicle_state: below the generator's 1 s goal delay at 100 Hz). Fast heartbeat
      (10 ms) so a refused sample is re-sent about 10 ms after the reader made room.
      Simulated time may run slower or faster than wall time, so the deadline (wall clock) is
      only a 1 s stall detector. Must be selected on BOTH sides (RELIABLE readers do not match
      BEST_EFFORT writers).
    -->
    <data_writer profile_name="periodic_lockstep_writer">
      <topic>
        <historyQos>
          <kind>KEEP_ALL</kind>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>1024</max_samples>
          <max_instances>32</max_instances>
          <max_samples_per_instance>32</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time>
            <sec>60</sec>
            <nanosec>0</nanosec>
          </max_blocking_time>
        </reliability>
        <deadline>
          <period>
            <sec>1</sec>
            <nanosec>0</nanosec>
          </period>
        </deadline>
      </qos>
      <times>
        <heartbeatPeriod>
          <sec>0</sec>
          <nanosec>2000000</nanosec>
        </heartbeatPeriod>
        <nackResponseDelay>
          <sec>0</sec>
          <nanosec>0</nanosec>
        </nackResponseDelay>
      </times>
    </data_writer>

    <data_reader profile_name="periodic_lockstep_reader">
      <topic>
        <historyQos>
          <kind>KEEP_ALL</kind>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>1024</max_samples>
          <max_instances>32</max_instances>
          <max_samples_per_instance>32</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <deadline>
          <period>
            <sec>1</sec>
            <nanosec>0</nanosec>
          </period>
        </deadline>
      </qos>
      <times>
        <heartbeatResponseDelay>
          <sec>0</sec>
          <nanosec>0</nanosec>
        </heartbeatResponseDelay>
      </times>
    </data_reader>

    <!--
      QoS class "command_state": depth_goal, goal_status (aperiodic, low rate).
      * RELIABLE + TRANSIENT_LOCAL on BOTH sides: a planner/monitor that (re)starts late still
        receives the current goal and status of every vehicle (best effort or volatile on
        either side would make it behave volatile).
      * Writer KEEP_LAST 1 per instance: a late joiner gets only the CURRENT goal/status of each
        vehicle, never a superseded one. Reader KEEP_LAST 8: a slow reader still sees a burst of
        status transitions (ACCEPTED -> ACTIVE -> ...) in order.
      * No deadline: these topics are event driven.
      * Writer heartbeat 100 ms (default 3 s) so a lost goal is repaired quickly.
    -->
    <data_writer profile_name="command_state_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>32</max_samples>
          <max_instances>32</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
      </qos>
      <times>
        <heartbeatPeriod>
          <sec>0</sec>
          <nanosec>100000000</nanosec>
        </heartbeatPeriod>
      </times>
    </data_writer>

    <data_reader profile_name="command_state_reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>8</depth>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>256</max_samples>
          <max_instances>32</max_instances>
          <max_samples_per_instance>8</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
      </qos>
    </data_reader>

    <!--
      QoS class "status": thruster_status, published by the thruster driver at >= 10 Hz
      (and on every change of armed/neutral/saturated).
      * RELIABLE + TRANSIENT_LOCAL, KEEP_LAST 1: a monitor that joins late immediately gets
        the current status (armed? neutral?); status changes are rare enough that reliable
        costs nothing and an "armed -> neutral" edge must not be lost.
      * Deadline 250 ms = 2.5 status periods at 10 Hz: a silent driver is noticed.
    -->
    <data_writer profile_name="status_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>32</max_samples>
          <max_instances>32</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <deadline>
          <period>
            <sec>0</sec>
            <nanosec>250000000</nanosec>
          </period>
        </deadline>
      </qos>
      <times>
        <heartbeatPeriod>
          <sec>0</sec>
          <nanosec>100000000</nanosec>
        </heartbeatPeriod>
      </times>
    </data_writer>

    <data_reader profile_name="status_reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>4</depth>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>128</max_samples>
          <max_instances>32</max_instances>
          <max_samples_per_instance>4</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <deadline>
          <period>
            <sec>0</sec>
            <nanosec>250000000</nanosec>
          </period>
        </deadline>
      </qos>
    </data_reader>

    <!--
      QoS class "plan": depth_plan, the generator's whole plan, published once per decision
      (and, in lockstep, again every few steps with an advanced watermark).
      * RELIABLE + TRANSIENT_LOCAL, KEEP_LAST 1 per vehicle: a controller that (re)starts,
        or a standby, has the active plan at once; a newer decision supersedes the older
        one (each sample carries the plan it continues from).
      * No deadline: a plan is not periodic. A dead generator is noticed by liveliness:
        AUTOMATIC, lease 1 s (the writer's participant asserts it every 0.5 s), or by the
        participant lease (3 s) when Fast DDS 2.9 lets the participant's other alive writers
        mask the dead one; the controller then flies the active plan to its end and holds
        its end depth (HOLD).
      * Heartbeat 20 ms and an immediate NACK answer: a lost plan fragment is repaired within
        one or two control periods.
    -->
    <data_writer profile_name="plan_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>32</max_samples>
          <max_instances>32</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration>
            <sec>1</sec>
            <nanosec>0</nanosec>
          </lease_duration>
          <announcement_period>
            <sec>0</sec>
            <nanosec>500000000</nanosec>
          </announcement_period>
        </liveliness>
      </qos>
      <times>
        <heartbeatPeriod>
          <sec>0</sec>
          <nanosec>20000000</nanosec>
        </heartbeatPeriod>
        <nackResponseDelay>
          <sec>0</sec>
          <nanosec>0</nanosec>
        </nackResponseDelay>
      </times>
    </data_writer>

    <data_reader profile_name="plan_reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>32</max_samples>
          <max_instances>32</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
      </qos>
      <times>
        <heartbeatResponseDelay>
          <sec>0</sec>
          <nanosec>0</nanosec>
        </heartbeatResponseDelay>
      </times>
    </data_reader>

  </profiles>
</dds>
