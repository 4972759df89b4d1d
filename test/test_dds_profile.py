# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""route_planner's Fast DDS profile: readers free a taken sample; the user's own config wins."""

import os
import xml.etree.ElementTree as ET

import pytest
from ship_routing.ros import dds_profile

NS = {'d': 'http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles'}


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
    assert len(root.findall('d:profiles/*', NS)) == 2      # no participant profile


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


def test_the_node_selects_it_before_rclpy_starts(tmp_path, monkeypatch):
    """route_planner's main sets the variables first (rmw_fastrtps reads them at init)."""
    rp = pytest.importorskip('ship_routing.ros.route_planner')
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
