<?xml version="1.0" encoding="UTF-8"?>
<!--
  Copyright 2026 ship_routing contributors
  SPDX-License-Identifier: Apache-2.0

  route_planner's Fast DDS profile (ship_routing/ros/dds_profile.py): rmw_fastrtps'
  own settings (its README, "Advance usage": SYNCHRONOUS publication,
  PREALLOCATED_WITH_REALLOC history, data sharing off), except that readers
  free a sample's buffer once it is taken (DYNAMIC) instead of keeping the
  largest one received for reuse.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
    <profiles>
        <publisher profile_name="ship_routing publisher" is_default_profile="true">
            <qos>
                <publishMode>
                    <kind>SYNCHRONOUS</kind>
                </publishMode>
                <data_sharing>
                    <kind>OFF</kind>
                </data_sharing>
            </qos>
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
