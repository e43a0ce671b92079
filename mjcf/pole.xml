<!-- Rigid pole for 3D scenes: a fixed vertical cylinder (254 mm diameter by default)
     standing on the ground; the build places its axis ahead of the vehicle at the
     pole's lateral offset and sets its radius. Contact with the vehicle goes through
     explicit pairs. -->
<mujoco model="mjcrash-pole">
  <asset>
    <material name="barrier" rgba="0.35 0.35 0.38 1"/>
  </asset>
  <worldbody>
    <body name="pole" pos="0.127 0 0">
      <geom name="pole" type="cylinder" size="0.127 1.5" pos="0 0 1.5" material="barrier"
            contype="0" conaffinity="0" group="0"/>
    </body>
  </worldbody>
</mujoco>
