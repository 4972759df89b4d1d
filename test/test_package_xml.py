# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""package.xml parses as ROS tools parse it and declares what the code uses."""

from catkin_pkg.package import parse_package
from conftest import PACKAGE_ROOT


def test_package_xml_is_valid_format_3():
    """catkin_pkg parses and validates the manifest; it is an ament_python package."""
    pkg = parse_package(str(PACKAGE_ROOT / 'package.xml'))
    pkg.validate()
    assert pkg.name == 'ship_routing'
    assert pkg.package_format == 3
    assert pkg.get_build_type() == 'ament_python'


def test_runtime_dependencies_are_declared():
    """Every ROS package and rosdep key the code imports is an exec_depend."""
    pkg = parse_package(str(PACKAGE_ROOT / 'package.xml'))
    exec_deps = {d.name for d in pkg.exec_depends}
    needed = {'rclpy', 'nav_msgs', 'sensor_msgs', 'geometry_msgs', 'std_msgs',
              'visualization_msgs', 'diagnostic_msgs', 'python3-numpy',
              'python3-scipy', 'python3-pyproj'}
    assert needed <= exec_deps, sorted(needed - exec_deps)


def test_version_matches_setup_py():
    """package.xml and setup.py carry the same version."""
    pkg = parse_package(str(PACKAGE_ROOT / 'package.xml'))
    setup_py = (PACKAGE_ROOT / 'setup.py').read_text(encoding='utf-8')
    assert "version='%s'" % pkg.version in setup_py
