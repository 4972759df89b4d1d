# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""ship_routing's Fast DDS profile: readers free a taken sample; the user's own config wins."""

import os
import xml.etree.ElementTree as ET

from conftest import PACKAGE_ROOT
import numpy as np
import pytest
from ship_routing.ros import dds_profile
from ship_routing.units import nm_to_m

NS = {'d': 'http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles'}
#: The nodes that select the profile before rclpy starts.
NODES = ('route_planner', 'forecast_publisher', 'synthetic_sea')


def test_the_profile_keeps_the_rmw_settings_but_readers_free_what_they_took():
    """rmw_fastrtps' own settings (its README) for writers; DYNAMIC histories for readers."""
    root = ET.parse(dds_profile.PROFILE).getroot()
    writer = root.find('d:profiles/d:publisher', NS)
    reader = root.find('d:profiles/d:subscriber', NS)
    for endpoint in (writer, reader):
        assert endpoint.get('is_default_profile') == 'true'
        assert endpoint.find('d:qos/d:data_sharing/d:kind', NS).text == 'OFF'
    assert writer.find('d:qos/d:publishMode/d:kind', NS).text == 'SYNCHRONOUS'
    assert writer.find('d:historyMemoryPolicy', NS).text == 'PREALLOCATED_WITH_REALLOC'
    assert reader.find('d:historyMemoryPolicy', NS).text == 'DYNAMIC'
    assert len(root.findall('d:profiles/*', NS)) == 3


def test_writers_offer_their_samples_again_every_tenth_of_a_second():
    """
    A fragment lost on the way is sent again at the writer's next heartbeat: 0.1 s, not 3 s.

    (Fast DDS' default period is 3 s: a 72 MB forecast whose fragment was
    dropped reached route_planner about 3 s late, in 3 of 10 runs.)
    """
    root = ET.parse(dds_profile.PROFILE).getroot()
    times = root.find('d:profiles/d:publisher/d:times', NS)
    assert [child.tag.split('}')[1] for child in times] == ['heartbeatPeriod']
    period = times.find('d:heartbeatPeriod', NS)
    seconds = int(period.find('d:sec', NS).text) + int(period.find('d:nanosec', NS).text) * 1e-9
    assert seconds == pytest.approx(0.1, abs=1e-12)
    reader = root.find('d:profiles/d:subscriber', NS)
    assert reader.find('d:times', NS) is None        # its responses stay Fast DDS' own


def test_the_participant_announces_every_half_second_with_the_rmw_discovery_histories():
    """Fast DDS' 3 s announcement period made a late joiner wait for a running publisher."""
    root = ET.parse(dds_profile.PROFILE).getroot()
    participant = root.find('d:profiles/d:participant', NS)
    assert participant.get('is_default_profile') == 'true'
    builtin = participant.find('d:rtps/d:builtin', NS)
    period = builtin.find('d:discovery_config/d:leaseAnnouncement', NS)
    seconds = int(period.find('d:sec', NS).text) + int(period.find('d:nanosec', NS).text) * 1e-9
    assert seconds == 0.5
    # What rmw_fastrtps sets itself unless RMW_FASTRTPS_USE_QOS_FROM_XML=1 (which we set).
    for name in ('readerHistoryMemoryPolicy', 'writerHistoryMemoryPolicy'):
        assert builtin.find('d:' + name, NS).text == 'PREALLOCATED_WITH_REALLOC'
    # Nothing else of the participant: the rmw's transports and discovery range stay its own.
    assert [child.tag.split('}')[1] for child in participant.find('d:rtps', NS)] == ['builtin']
    assert len(builtin.find('d:discovery_config', NS)) == 1


def test_the_profile_is_selected_only_where_fast_dds_is_not_configured(tmp_path):
    env = {}
    assert dds_profile.use_shipped_profile(env, str(tmp_path))
    assert env == {'FASTRTPS_DEFAULT_PROFILES_FILE': dds_profile.PROFILE,
                   'RMW_FASTRTPS_USE_QOS_FROM_XML': '1'}
    assert dds_profile.use_shipped_profile({'RMW_IMPLEMENTATION': 'rmw_fastrtps_cpp'},
                                           str(tmp_path))
    for given in ({'FASTRTPS_DEFAULT_PROFILES_FILE': 'mine.xml'},
                  {'FASTDDS_DEFAULT_PROFILES_FILE': 'mine.xml'},
                  {'RMW_FASTRTPS_USE_QOS_FROM_XML': '0'},
                  {'RMW_IMPLEMENTATION': 'rmw_cyclonedds_cpp'},
                  {'SHIP_ROUTING_DDS_PROFILE': '0'}):
        env = dict(given)
        assert not dds_profile.use_shipped_profile(env, str(tmp_path)), given
        assert env == given
    (tmp_path / dds_profile.CWD_PROFILE).write_text('<dds/>')
    env = {}
    assert not dds_profile.use_shipped_profile(env, str(tmp_path)) and env == {}


@pytest.mark.parametrize('node', NODES)
def test_the_node_selects_it_before_rclpy_starts(node, tmp_path, monkeypatch):
    """Each node's main sets the variables first (rmw_fastrtps reads them at init)."""
    pytest.importorskip('rclpy')
    import importlib
    rp = importlib.import_module('ship_routing.ros.' + node)
    seen = {}

    def run(name, make_node, args=None, **kwargs):
        names = ('FASTRTPS_DEFAULT_PROFILES_FILE', 'RMW_FASTRTPS_USE_QOS_FROM_XML')
        seen.update({k: os.environ.get(k) for k in names})
        return 0
    for name in dds_profile.USER_CONFIG_ENV + (dds_profile.SWITCH_ENV, 'RMW_IMPLEMENTATION'):
        monkeypatch.delenv(name, raising=False)
    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(rp.lifetime, 'run', run)
    try:
        assert rp.main() == 0
    finally:
        for name in ('FASTRTPS_DEFAULT_PROFILES_FILE', 'RMW_FASTRTPS_USE_QOS_FROM_XML'):
            os.environ.pop(name, None)
    assert seen == {'FASTRTPS_DEFAULT_PROFILES_FILE': dds_profile.PROFILE,
                    'RMW_FASTRTPS_USE_QOS_FROM_XML': '1'}


@pytest.mark.ros
def test_a_default_configured_peer_and_the_profiled_node_reach_each_other(tmp_path, monkeypatch):
    """
    A publisher with Fast DDS' defaults (no profile) feeds route_planner, which selects its own.

    The client's wave field reaches the node (refused or accepted, it is
    seen) and the node's diagnostics reach the client: both directions.
    """
    from diagnostic_msgs.msg import DiagnosticArray
    from sensor_msgs.msg import PointCloud2
    from ship_routing.ros import conversions as cv
    from ship_routing.ros import launcher
    from ship_routing.ros import route_planner as rp
    from ship_routing.sea import fields
    for name in dds_profile.USER_CONFIG_ENV + (dds_profile.SWITCH_ENV,):
        monkeypatch.delenv(name, raising=False)
    x = np.linspace(-nm_to_m(300.0), nm_to_m(300.0), 11)
    y = np.linspace(-nm_to_m(150.0), nm_to_m(150.0), 6)
    ones = np.ones((1, y.size, x.size))
    waves = fields.WaveField(x, y, 2.0 * ones, ones, 0.0 * ones, tp=8.0 * ones,
                             t=np.array([0.0]))
    cloud = cv.wave_field_to_cloud(waves, 'map', cv.parse_utc('2026-01-15T00:00:00Z'))
    domain = launcher.domain_id(offset=7)
    client = launcher.Client(domain, name='default_peer')
    try:
        assert 'FASTRTPS_DEFAULT_PROFILES_FILE' not in os.environ   # the client: defaults
        diag = client.subscribe(DiagnosticArray, '/diagnostics', 10)
        with launcher.running(lambda: launcher.NodeProcess(
                launcher.ROUTE_PLANNER, domain, tmp_path, {'land.builtin': 'false'},
                PACKAGE_ROOT / 'config' / 'route_planner.yaml')) as procs:
            client.publish(PointCloud2, 'wave_field', cloud, rp.LATCHED_QOS, 60.0)

            def has_waves(msg):
                return any(kv.key == 'has_wave_field' and kv.value == 'true'
                           for status in msg.status for kv in status.values)
            got = client.wait_for_message(diag, has_waves, 60.0)
            assert got is not None, procs[0].log()[-2000:]
    finally:
        client.close()
