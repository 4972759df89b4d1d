# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
ship_routing's Fast DDS profile: readers free what they took; participants announce often.

rmw_fastrtps gives every endpoint a ``PREALLOCATED_WITH_REALLOC`` history
(its README, "Advance usage"): a reader's buffer grows to the largest
sample it received and is kept for reuse, so route_planner held a second
copy of its largest ``wave_field`` for its whole life (72 MB for the Ushant
forecast, beside the field decoded from it).  The shipped profile
(``fastdds_profiles.xml``) keeps the rmw's own settings (synchronous
publication, ``PREALLOCATED_WITH_REALLOC`` writers, data sharing off) and
gives the readers ``DYNAMIC`` histories (``DYNAMIC_RESERVE_MEMORY_MODE``:
a sample's buffer is freed when it leaves the history, i.e. once taken).

Its participant announces itself every 0.5 s (``leaseAnnouncement``;
Fast DDS' default 3 s) and keeps the rmw's ``PREALLOCATED_WITH_REALLOC``
discovery histories.  A participant that starts later than another learns
of it only at that one's next announcement (measured on loopback with
rmw_fastrtps' ``LOCALHOST`` transports: a late subscriber matched a running
default-configured publisher 1.8-2.6 s after it started, 4 times in 4; one
announcing every 0.5 s, at once, 4 in 4), so a route_planner restarted
beside a running forecast publisher waited up to 3 s for its latched
fields.  route_planner, forecast_publisher and synthetic_sea select it;
any peer with Fast DDS' defaults still matches them (the same wire
protocol; only the timing of announcements and the memory of histories
differ).

:func:`use_shipped_profile` selects it before ``rclpy.init``
(``FASTRTPS_DEFAULT_PROFILES_FILE`` and ``RMW_FASTRTPS_USE_QOS_FROM_XML=1``,
the rmw's documented way) unless Fast DDS is configured already: either
variable, or ``FASTDDS_DEFAULT_PROFILES_FILE``, set, or a
``DEFAULT_FASTRTPS_PROFILES.xml`` in the working directory; another RMW
than Fast DDS, or ``SHIP_ROUTING_DDS_PROFILE=0``, leaves it alone too.
"""

import os

#: The shipped profile.
PROFILE = os.path.join(os.path.dirname(os.path.abspath(__file__)), 'fastdds_profiles.xml')
#: Set to 0 to keep rmw_fastrtps' own history memory policy.
SWITCH_ENV = 'SHIP_ROUTING_DDS_PROFILE'
#: The variables of a Fast DDS configured by its user (then left alone).
USER_CONFIG_ENV = ('FASTRTPS_DEFAULT_PROFILES_FILE', 'FASTDDS_DEFAULT_PROFILES_FILE',
                   'RMW_FASTRTPS_USE_QOS_FROM_XML')
#: The profile Fast DDS loads from the working directory by itself.
CWD_PROFILE = 'DEFAULT_FASTRTPS_PROFILES.xml'


def use_shipped_profile(env=None, cwd=None):
    """
    Select the shipped profile in ``env`` (default ``os.environ``); return True if selected.

    Call before ``rclpy.init``.  Nothing changes when Fast DDS is configured
    already, another RMW is chosen, or ``SHIP_ROUTING_DDS_PROFILE`` is 0.
    """
    env = os.environ if env is None else env
    cwd = os.getcwd() if cwd is None else cwd
    rmw = env.get('RMW_IMPLEMENTATION', '').strip()
    if (env.get(SWITCH_ENV, '').strip() == '0' or (rmw and not rmw.startswith('rmw_fastrtps'))
            or any(env.get(name, '') != '' for name in USER_CONFIG_ENV)
            or os.path.isfile(os.path.join(cwd, CWD_PROFILE))
            or not os.path.isfile(PROFILE)):
        return False
    env['FASTRTPS_DEFAULT_PROFILES_FILE'] = PROFILE
    env['RMW_FASTRTPS_USE_QOS_FROM_XML'] = '1'
    return True
