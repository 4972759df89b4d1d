<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>ship_routing</name>
  <version>0.1.0</version>
  <description>
    Minimum-time ship routing through forecast waves and ocean currents:
    Hamilton's calculus-of-variations relaxation, Fales' current optimiser,
    Ranta's composite sailing, published as nav_msgs/Path with the heading
    to steer on every leg.
  </description>
  <maintainer email="dev@ship-routing.invalid">ship_routing developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>builtin_interfaces</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-pyproj</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-numba</exec_depend>
  <exec_depend>python3-xarray</exec_depend>
  <exec_depend>python3-netcdf4</exec_depend>
  <exec_depend>python3-cfgrib</exec_depend>
  <exec_depend>python3-eccodes</exec_depend>
  <exec_depend>python3-distributed</exec_depend>
  <exec_depend>python3-global-land-mask-pip</exec_depend>
  <exec_depend>python3-shapely</exec_depend>
  <exec_depend>python3-platformdirs</exec_depend>
  <exec_depend>python3-threadpoolctl</exec_depend>

  <test_depend>ament_copyright</test_depend>
  <test_depend>ament_flake8</test_depend>
  <test_depend>ament_pep257</test_depend>
  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-hypothesis</test_depend>
  <test_depend>python3-catkin-pkg-modules</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
