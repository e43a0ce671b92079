<!-- Rigid barrier: a fixed wall whose face is the plane x = 0, facing -x. In 1-D
     scenes it is geometry only (the barrier elements are anchored to the world);
     3D scenes collide with it. -->
<mujoco model="mjcrash-barrier">
  <asset>
    <material name="barrier" rgba="0.35 0.35 0.38 1"/>
  </asset>
  <worldbody>
    <body name="barrier" pos="0 0 0">
      <geom name="barrier_face" type="box" size="0.5 2.0 0.8" pos="0.5 0 0.8" material="barrier"
            contype="0" conaffinity="0" group="0"/>
    </body>
  </worldbody>
</mujoco>
