<!-- Rigid wall for 3D scenes: a fixed block whose face is the plane x = 0 (facing -x),
     wide enough for the vehicle to slide along it. The build turns it by the wall's
     angle and sizes it; the vehicle's load paths meet it through explicit contact
     pairs (the geom itself collides with nothing). -->
<mujoco model="mjcrash-wall">
  <asset>
    <material name="barrier" rgba="0.35 0.35 0.38 1"/>
  </asset>
  <worldbody>
    <body name="wall" pos="0 0 0">
      <geom name="wall" type="box" size="0.5 4.0 0.75" pos="0.5 0 0.75" material="barrier"
            contype="0" conaffinity="0" group="0"/>
    </body>
  </worldbody>
</mujoco>
