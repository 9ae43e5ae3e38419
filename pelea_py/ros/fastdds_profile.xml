<?xml version="1.0" encoding="UTF-8" ?>
<!-- Initial discovery announcements every 50 ms for the first 3 s of a participant: the nodes of a
     run start over ~2.5 s on two cores, and a participant that had stopped announcing when a later
     one came up was only found at its next periodic announcement (measured: the observer matched
     every topic at 4.0 s; with 3 s of announcements, at 2.6 s). Discovery range stays
     ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST. -->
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
</profiles>
