# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""Packaging for ship_routing, an ament_python ROS 2 package."""

from glob import glob
import os

from setuptools import find_packages
from setuptools import setup

PACKAGE = 'ship_routing'

setup(
    name=PACKAGE,
    version='0.1.0',
    packages=find_packages(exclude=['test', 'test.*']),
    # route_planner's Fast DDS profile (ship_routing/ros/dds_profile.py).
    package_data={'ship_routing.ros': ['fastdds_profiles.xml']},
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + PACKAGE]),
        ('share/' + PACKAGE, ['package.xml']),
        (os.path.join('share', PACKAGE, 'config'), glob('config/*.yaml')),
        (os.path.join('share', PACKAGE, 'launch'), glob('launch/*.launch.py')),
        (os.path.join('share', PACKAGE, 'rviz'), glob('rviz/*.rviz')),
        # The bringup's sea:=forecast writes the example forecast with it when missing.
        (os.path.join('share', PACKAGE, 'examples'), ['examples/make_forecast_files.py']),
    ],
    python_requires='>=3.10',
    install_requires=[
        'setuptools',
        'numpy>=1.24',
        'scipy>=1.10',
        'pyproj>=3.4,<3.8',
        'matplotlib>=3.6',
        'PyYAML>=6',
        'numba>=0.59',
        'xarray>=2023.1',
        'netCDF4>=1.6',
        'cfgrib>=0.9.10',
        'eccodes>=2.37',
        'dask[distributed]>=2023.1',
        'global-land-mask>=1.0',
        'shapely>=2.0',
        'platformdirs>=3',
        'threadpoolctl>=3',
    ],
    extras_require={
        'test': [
            'pytest>=7',
            'hypothesis>=6',
            'catkin_pkg>=1.0',
            'flake8>=7',
            'pydocstyle>=6',
            'flake8-quotes',
            'flake8-import-order',
            'flake8-builtins',
            'flake8-comprehensions',
            'flake8-docstrings',
        ],
    },
    zip_safe=True,
    maintainer='ship_routing developers',
    maintainer_email='dev@ship-routing.invalid',
    description='Minimum-time ship routing through waves and currents (ROS 2).',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'ship-routing = ship_routing.cli:main',
            'route_planner = ship_routing.ros.route_planner:main',
            'synthetic_sea = ship_routing.ros.synthetic_sea:main',
            'forecast_publisher = ship_routing.ros.forecast_publisher:main',
            'ship_simulator = ship_routing.ros.ship_simulator:main',
        ],
    },
)
