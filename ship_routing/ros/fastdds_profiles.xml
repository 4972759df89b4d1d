<?xml version="1.0" encoding="UTF-8"?>
<!--
  Copyright 2026 ship_routing contributors
  SPDX-License-Identifier: Apache-2.0

  ship_routing's Fast DDS profile (ship_routing/ros/dds_profile.py): rmw_fastrtps'
  own settings (its README, "Advance usage": SYNCHRONOUS publication,
  PREALLOCATED_WITH_REALLOC history, data sharing off, builtin discovery histories
  PREALLOCATED_WITH_REALLOC), except that readers free a sample's buffer once it is
  taken (DYNAMIC) instead of keeping the largest one received for reuse, and that a
  participant announces itself every 0.5 s instead of every 3 s: a node that starts
  after this one learns of it at its next announcement, and only then matches its
  endpoints (a route_planner restarted beside a running forecast publisher waited
  up to 3 s for its latched fields), and that a writer sends its heartbeat every
  0.1 s instead of every 3 s: a reader asks again for a lost fragment only
  after a heartbeat, and a 72 MB forecast with one fragment dropped reached
  route_planner about 3 s late (Fast DDS' documentation, "Large Data Rates":
  "Tuning Heartbeat Period").
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
    <profiles>
        <participant profile_name="ship_routing participant" is_default_profile="true">
            <rtps>
                <builtin>
                    <discovery_config>
                        <leaseAnnouncement>
                            <sec>0</sec>
                            <nanosec>500000000</nanosec>
                        </leaseAnnouncement>
                    </discovery_config>
                    <readerHistoryMemoryPolicy>PREALLOCATED_WITH_REALLOC</readerHistoryMemoryPolicy>
                    <writerHistoryMemoryPolicy>PREALLOCATED_WITH_REALLOC</writerHistoryMemoryPolicy>
                </builtin>
            </rtps>
        </participant>
        <publisher profile_name="ship_routing publisher" is_default_profile="true">
            <qos>
                <publishMode>
                    <kind>SYNCHRONOUS</kind>
                </publishMode>
                <data_sharing>
                    <kind>OFF</kind>
                </data_sharing>
            </qos>
            <times>
                <heartbeatPeriod>
                    <sec>0</sec>
                    <nanosec>100000000</nanosec>
                </heartbeatPeriod>
            </times>
            <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
        </publisher>
        <subscriber profile_name="ship_routing subscriber" is_default_profile="true">
            <qos>
                <data_sharing>
                    <kind>OFF</kind>
                </data_sharing>
            </qos>
            <historyMemoryPolicy>DYNAMIC</historyMemoryPolicy>
        </subscriber>
    </profiles>
</dds>
