<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>ffrs_coordinator</name>
  <version>0.1.0</version>
  <description>
    DDS-free core of the ffrs fleet coordinator: paired routes for the water-shooting and
    hose-extension robots, the following schedule, and the hose rollback manoeuvre with the laid
    hose checked for length and bend radius. Plain C++ on ffrs_core.
  </description>
  <maintainer email="maintainers@ffrs.invalid">ffrs maintainers</maintainer>
  <license>Apache-2.0</license>

  <buildtool_depend>cmake</buildtool_depend>
  <buildtool_depend>ffrs_cmake</buildtool_depend>

  <depend>ffrs_core</depend>
  <depend>ffrs_io</depend>
  <build_depend>cli11</build_depend>

  <test_depend>gtest</test_depend>

  <export>
    <build_type>cmake</build_type>
  </export>
</package>
