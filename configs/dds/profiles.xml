<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Fast DDS 2.9 XML profiles of the UUV depth-control stack.

  Loading: every service loads this file explicitly (uuv::dds::Participant, path from its
  config or the environment variable FASTRTPS_DEFAULT_PROFILES_FILE - the FASTDDS_* name only
  exists from Fast DDS 3.0). Profile names are referenced from ONE place in the code:
  services/dds/include/uuv/dds/topics.hpp (QoS class "X" -> profiles "X_writer"/"X_reader").

  Format rules for 2.9 followed here: history and resource limits live under <topic>
  (<historyQos>, <resourceLimitsQos>), not under <qos>; <qos> carries durability, deadline,
  reliability, liveliness; durations are <sec>/<nanosec>.

  Timing basis: the control loop runs at 100 Hz (period 10 ms). Periodic topics get a deadline
  of 25 ms = 2.5 control periods: one late or lost sample is tolerated (2 periods pass without
  an event), two consecutive losses raise a deadline-missed event that the consumer turns into
  HOLD / failsafe. If a deployment changes the control rate, scale the periodic deadlines
  (writer offered period must stay <= reader requested period, or the endpoints do not match).

  Instances: every message is keyed by vehicle_id, so all limits below are per vehicle.
  max_instances = 32 bounds memory for a fleet (Fast DDS' default would be 10).
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>

    <!--
      Transport: UDPv4 only (loopback included), no shared memory.
      Fast DDS 2.9.1's shared-memory transport does not reliably recover when a process is
      killed (kill -9, a crash, power loss of a payload computer) and restarted (likely cause:
      its port segments outlive the process): a restarted controller could stay unmatched to
      the setpoint writer (its reader unmatched while the writer reported a match) and IDLE.
      Over UDP restarts match every time (tests/e2e restart_controller_repeatedly); UDP over
      loopback is not slower in the bare ping-pong of `make bench`. Cf. eProsima/Fast-DDS#2057,
      #2811, #5053 (docs/decisions.md, "UDP only").
      To try SHM anyway on one host: delete <userTransports> and <useBuiltinTransports> below.
    -->
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>uuv_udp</transport_id>
        <type>UDPv4</type>
      </transport_descriptor>
    </transport_descriptors>

    <!--
      Participant. Liveliness of the participant itself: leaseDuration 3 s (default 20 s)
      with an announcement every 1 s (default 3 s), so a crashed peer is dropped, and its
      writers unmatched, within ~3 s instead of 20 s. In 2.9 an alive AUTOMATIC writer of
      another participant can mask a dead one until this lease expires, so the short lease
      bounds how long a failsafe can be masked. Three announcements fit in one lease, so a
      single lost announcement does not drop a live peer. Discovery stays SIMPLE multicast.
      is_default_profile: participants created with default QoS (tools, tests) get it too.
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
    <!--
      Ownership: uuv/thrust_command is EXCLUSIVE on both sides, set in code on top
      of this class (uuv::dds::detail::ParticipantCore::adjust_*_qos, one topic, so the other
      periodic topics keep SHARED and their monitors/injectors are unchanged). Each vehicle's
      command instance is owned by the strongest alive writer; the strength comes from the
      launch file (services[*].ownership_strength -> $UUV_OWNERSHIP_STRENGTH) or
      the service option ownership-strength. A weaker writer is ignored by the driver / simulator; the owner is
      dropped when it misses the reader's deadline (25 ms) or loses liveliness or is unmatched,
      and the next strongest alive writer takes over (hot standby, configs/launch/sim_standby.yaml).
      A reader of thrust_command must request EXCLUSIVE too, or it never matches.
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
      vehicle_state: below the generator's 1 s goal delay at 100 Hz).
      Acknowledgements bound the speed: a KEEP_ALL writer whose instance holds 32 unacknowledged
      samples blocks in write() until the readers acknowledge (Fast DDS 2.9 sends no heartbeat
      for that; it waits for the periodic one), and a reader answers a heartbeat only after its
      heartbeatResponseDelay (default 5 ms): a slow periodic heartbeat would cap the lockstep
      round trip whatever the CPU. So: heartbeat every 2 ms while samples are unacknowledged
      (none when all are), readers answer at once (heartbeatResponseDelay 0), a requested
      re-send goes out at once (nackResponseDelay 0). Simulated time may run slower or faster
      than wall time, so the deadline (wall clock) below is only what a tool using the bare
      profile offers; the services request and offer none in lockstep
      (service::periodic_endpoint: Fast DDS 2.9 restarts a deadline timer on every sample).
      Must be selected on BOTH sides (RELIABLE readers do not match BEST_EFFORT writers).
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
      * Deadline 250 ms = 2.5 status periods at 10 Hz: a silent driver is noticed (realtime;
        lockstep writers offer none: service::status_endpoint).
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
