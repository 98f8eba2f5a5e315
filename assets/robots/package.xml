<?xml version="1.0"?>
<package format="2">
  <name>teachbench_robots</name>
  <version>0.1.0</version>
  <description>teachbench bundled robot models (our own simple URDFs and meshes)</description>
  <maintainer email="teachbench@example.org">teachbench</maintainer>
  <license>BSD</license>
</package>
