<!-- Offset rigid barrier for 3D scenes (e.g. IIHS small overlap, 25 %): a fixed block
     whose face is the plane x = 0 and whose inner edge lies at y = 0; the build moves
     the edge to the overlap line on the struck side and sizes the block. Contact with
     the vehicle's load paths goes through explicit pairs. -->
<mujoco model="mjcrash-offset-barrier">
  <asset>
    <material name="barrier" rgba="0.35 0.35 0.38 1"/>
  </asset>
  <worldbody>
    <body name="barrier" pos="0 0 0">
      <geom name="barrier" type="box" size="0.5 0.75 0.75" pos="0.5 0.75 0.75"
            material="barrier" contype="0" conaffinity="0" group="0"/>
    </body>
  </worldbody>
</mujoco>
