# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
Bring up a trial: a sea (synthetic_sea or forecast_publisher) and route_planner.

``ros2 launch ship_routing bringup.launch.py`` starts ``synthetic_sea`` and
``route_planner`` with the installed ``config/*.yaml`` (keyed ``/**``, so they
apply under any namespace).  Arguments: ``namespace`` (every node),
``planner_params``, ``sea_params`` and ``forecast_params`` (parameter
files), ``sea`` ('synthetic', 'forecast': the forecast_publisher, or 'none':
bring your own publisher on ``wave_field``/``current_field``; any other
value is refused), ``autostart`` (false: leave the lifecycle to a manager),
``rviz`` (true: also start RViz with rviz/ship_routing.rviz) and ``sim``
(true: also start ship_simulator, sailing the same sea, and run
route_planner on its ``/clock``).  With the synthetic sea, route_planner's
``land.builtin`` is off (Hamilton's sea is not on the earth); otherwise on.

``sea:=forecast`` reads ``waves:=FILE.grib2``, ``currents:=FILE.nc`` and
``wind:=FILE.grib2`` (a 10 m wind, published on ``wind_field``) when given.
Without waves and currents, and with the installed ``forecast_params``, it reads
the example North Atlantic forecast in ``forecast_dir`` (default
``$ROS_HOME/ship_routing/forecast``, ``~/.ros/...``), written there first by
the installed ``examples/make_forecast_files.py`` when missing (once, some
15 s): it plans out of the box.
"""

import os
import sys

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument
from launch.actions import ExecuteProcess
from launch.actions import LogInfo
from launch.actions import OpaqueFunction
from launch.actions import RegisterEventHandler
from launch.conditions import IfCondition
from launch.event_handlers import OnProcessExit
from launch.substitutions import LaunchConfiguration
from launch.substitutions import PythonExpression
from launch_ros.actions import Node

PACKAGE = 'ship_routing'
SEAS = ['synthetic', 'forecast', 'none']
#: The example forecast make_forecast_files.py writes (examples/ushant_new_york.yaml's).
EXAMPLE_WAVES = 'ww3_north_atlantic.grib2'
EXAMPLE_CURRENTS = 'cmems_north_atlantic.nc'


def default_forecast_dir():
    """Return where the example forecast is kept: $ROS_HOME/ship_routing/forecast."""
    home = os.environ.get('ROS_HOME') or os.path.join(os.path.expanduser('~'), '.ros')
    return os.path.join(home, PACKAGE, 'forecast')


def forecast_actions(context, share):
    """Return forecast_publisher (and the writing of the example files it needs first)."""
    namespace = LaunchConfiguration('namespace')
    params_file = LaunchConfiguration('forecast_params').perform(context)
    waves = LaunchConfiguration('waves').perform(context)
    currents = LaunchConfiguration('currents').perform(context)
    wind = LaunchConfiguration('wind').perform(context)
    folder = LaunchConfiguration('forecast_dir').perform(context)
    installed = os.path.join(share, 'config', 'forecast_publisher.yaml')
    files = {}
    write = None
    if waves or currents:
        files = {name: path for name, path in (('waves.path', waves), ('currents.path', currents))
                 if path}
    elif os.path.realpath(params_file) == os.path.realpath(installed):
        files = {'waves.path': os.path.join(folder, EXAMPLE_WAVES),
                 'currents.path': os.path.join(folder, EXAMPLE_CURRENTS)}
        if not all(os.path.isfile(path) for path in files.values()):
            write = ExecuteProcess(
                cmd=[sys.executable, os.path.join(share, 'examples', 'make_forecast_files.py'),
                     '--out', folder],
                name='make_forecast_files', output='screen')
    if wind:
        files['wind.path'] = wind           # beside the given (or the example) files
    publisher = Node(package=PACKAGE, executable='forecast_publisher',
                     name='forecast_publisher', namespace=namespace, output='screen',
                     parameters=[params_file, files])
    if write is None:
        return [publisher]
    return [LogInfo(msg=f'writing the example forecast into {folder} (once)'), write,
            RegisterEventHandler(OnProcessExit(target_action=write, on_exit=[publisher]))]


def generate_launch_description():
    """Return the launch description of the bringup (see the module docstring)."""
    share = get_package_share_directory(PACKAGE)
    namespace = LaunchConfiguration('namespace')
    sea = LaunchConfiguration('sea')
    return LaunchDescription([
        DeclareLaunchArgument('namespace', default_value='',
                              description='Namespace of every node.'),
        DeclareLaunchArgument('planner_params',
                              default_value=os.path.join(share, 'config', 'route_planner.yaml'),
                              description='Parameter file of route_planner.'),
        DeclareLaunchArgument('sea_params',
                              default_value=os.path.join(share, 'config', 'synthetic_sea.yaml'),
                              description='Parameter file of synthetic_sea.'),
        DeclareLaunchArgument('forecast_params',
                              default_value=os.path.join(share, 'config',
                                                         'forecast_publisher.yaml'),
                              description='Parameter file of forecast_publisher.'),
        DeclareLaunchArgument('sea', default_value='synthetic', choices=SEAS,
                              description="'synthetic' (synthetic_sea), 'forecast' "
                                          "(forecast_publisher) or 'none' (a publisher of "
                                          'your own).'),
        DeclareLaunchArgument('waves', default_value='',
                              description='sea:=forecast: the GRIB2 wave file (default: the '
                                          'example forecast, see forecast_dir).'),
        DeclareLaunchArgument('currents', default_value='',
                              description='sea:=forecast: the NetCDF current file.'),
        DeclareLaunchArgument('wind', default_value='',
                              description='sea:=forecast: a GRIB2 or NetCDF 10 m wind file '
                                          '(published on wind_field; needs a ship.file ship '
                                          'with a wind model).'),
        DeclareLaunchArgument('forecast_dir', default_value=default_forecast_dir(),
                              description='sea:=forecast without waves/currents: where the '
                                          'example forecast is read (and written when '
                                          'missing).'),
        DeclareLaunchArgument('autostart', default_value='true',
                              description='route_planner configures and activates itself.'),
        DeclareLaunchArgument('rviz', default_value='false', description='Start RViz.'),
        # issue #19: sim:=true adds ship_simulator (it owns /clock) and puts the planner on it.
        DeclareLaunchArgument('sim', default_value='false',
                              description='Start ship_simulator and plan on its sim time.'),
        Node(package=PACKAGE, executable='ship_simulator', name='ship_simulator',
             namespace=namespace, output='screen',
             parameters=[os.path.join(share, 'config', 'ship_simulator.yaml')],
             condition=IfCondition(LaunchConfiguration('sim'))),
        Node(package=PACKAGE, executable='synthetic_sea', name='synthetic_sea',
             namespace=namespace, output='screen',
             parameters=[LaunchConfiguration('sea_params')],
             condition=IfCondition(PythonExpression(["'", sea, "' == 'synthetic'"]))),
        OpaqueFunction(function=forecast_actions, args=[share],
                       condition=IfCondition(PythonExpression(["'", sea, "' == 'forecast'"]))),
        Node(package=PACKAGE, executable='route_planner', name='route_planner',
             namespace=namespace, output='screen',
             parameters=[LaunchConfiguration('planner_params'),
                         {'autostart': LaunchConfiguration('autostart'),
                          'use_sim_time': LaunchConfiguration('sim'),   # issue #19
                          # The synthetic sea is not on the earth: no shipped coastline.
                          'land.builtin': PythonExpression(["'", sea, "' != 'synthetic'"])}]),
        Node(package='rviz2', executable='rviz2', name='rviz2', namespace=namespace,
             arguments=['-d', os.path.join(share, 'rviz', 'ship_routing.rviz')],
             condition=IfCondition(LaunchConfiguration('rviz'))),
    ])
