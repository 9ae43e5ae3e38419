<?xml version="1.0" encoding="UTF-8" ?>
<!-- A split run's profile (the robot on its own host): the local profile's discovery, and reliable
     writers that announce what they hold every 200 ms instead of Fast DDS's 3 s, so that a sample
     lost while the link was down is sent again within a fraction of a second once it is back
     (measured with the default: a dispatch 1.2 s late after a 3 s outage, past its action's time-out). -->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <participant profile_name="pelea_participant" is_default_profile="true">
    <rtps>
      <builtin>
        <discovery_config>
          <initialAnnouncements>
            <count>60</count>
            <period><sec>0</sec><nanosec>50000000</nanosec></period>
          </initialAnnouncements>
        </discovery_config>
      </builtin>
    </rtps>
  </participant>
  <data_writer profile_name="pelea_split_writer" is_default_profile="true">
    <times>
      <heartbeatPeriod><sec>0</sec><nanosec>200000000</nanosec></heartbeatPeriod>
    </times>
  </data_writer>
</profiles>
