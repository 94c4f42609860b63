<!-- The planar four-bar of graphs/four-bar.toml as MuJoCo users model it: the open chain
     crank - coupler - rocker of hinges, the loop closed by a <connect> (a ball-joint
     constraint) at O4. MuJoCo counts 3 degrees of freedom (three hinges; the connect's three
     constraint rows are not subtracted). screwkit counts the screw system: 3 hinges + the
     connect's 3 rotations = 6 freedoms; the hinges and the connect's rotation about z span the
     planar 3-system, its rotations about x and y add 2, rank 5: mobility 1.

     Angles in degrees (MuJoCo's default): the crank at 60, the coupler turned -35.04568... from
     it and the rocker -133.61545... from the coupler, so each body's x axis runs along its link
     and the positions are the link lengths. -->
<mujoco model="planar four-bar with a connect">
  <compiler angle="degree"/>
  <default>
    <joint type="hinge" axis="0 0 1"/>
    <geom type="capsule" size="0.004"/>
  </default>
  <worldbody>
    <geom type="capsule" fromto="0 0 0 0.1 0 0"/>
    <body name="crank" euler="0 0 60">
      <joint name="O2"/>
      <geom fromto="0 0 0 0.04 0 0"/>
      <body name="coupler" pos="0.04 0 0" axisangle="0 0 1 -35.045682169702815">
        <joint name="A"/>
        <geom fromto="0 0 0 0.12 0 0"/>
        <site name="P" pos="0.06928203230275509 0.04 0"/>
        <body name="rocker" pos="0.12 0 0" euler="0 0 -133.61545164381621">
          <joint name="B"/>
          <geom fromto="0 0 0 0.09 0 0"/>
        </body>
      </body>
    </body>
  </worldbody>
  <equality>
    <connect name="O4" body1="rocker" body2="world" anchor="0.09 0 0"/>
  </equality>
  <actuator>
    <position name="crank" joint="O2" kp="1"/>
  </actuator>
</mujoco>
