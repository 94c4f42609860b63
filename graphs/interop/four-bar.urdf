<?xml version="1.0"?>
<!-- The planar four-bar of graphs/four-bar.toml (crank-rocker, crank at 60 deg, open assembly)
     as a URDF: the open chain frame - crank - coupler - rocker; the loop is closed by the
     revolute O4 in four-bar.closures.toml, because URDF cannot express loops.

     Each link frame sits at its parent joint with its x axis along the link, so the origins
     are the link lengths: crank a = 0.04, coupler b = 0.12 (rocker c = 0.09 reaches O4 in the
     closure file). The angles are the four-bar's at theta = 60 deg (graphs/four-bar.toml's
     phi + gamma = 0.43553500872781337 rad for the coupler, and the direction B -> O4 =
     -1.8964945539960494 rad for the rocker). The rocker frame is also turned upside down
     (roll = pi), its joint axis written as -z: the composed axis is world +z again.

     `screwkit mobility` of this file with its closure file four-bar.closures.toml says
     mobility 1, as it does of graphs/four-bar.toml. -->
<robot name="planar four-bar, crank-rocker (URDF)">
  <link name="frame"/>
  <link name="crank"/>
  <link name="coupler"/>
  <link name="rocker"/>

  <joint name="O2" type="continuous">
    <parent link="frame"/>
    <child link="crank"/>
    <origin xyz="0 0 0" rpy="0 0 1.0471975511965976"/>
    <axis xyz="0 0 1"/>
  </joint>

  <joint name="A" type="revolute">
    <parent link="crank"/>
    <child link="coupler"/>
    <origin xyz="0.04 0 0" rpy="0 0 -0.6116625424687843"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14" upper="3.14" effort="1" velocity="1"/>
  </joint>

  <joint name="B" type="revolute">
    <parent link="coupler"/>
    <child link="rocker"/>
    <origin xyz="0.12 0 0" rpy="3.141592653589793 0 -2.3320295627238625"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-3.14" upper="3.14" effort="1" velocity="1"/>
  </joint>
</robot>
