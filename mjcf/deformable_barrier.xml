<!-- Offset deformable barrier for 3D scenes (ODB, 40 % overlap): a crushable face in
     front of a fixed rigid block. The face is one strip here: a light body on a slide
     joint along +x (into the block) whose front is the plane x = 0; the build makes one
     strip per segment, sizes them and joins each to the block by its share of the
     face's crush law (an mjcrash.element actuator on a fixed tendon of the slide). -->
<mujoco model="mjcrash-deformable-barrier">
  <asset>
    <material name="barrier" rgba="0.35 0.35 0.38 1"/>
    <material name="honeycomb" rgba="0.85 0.78 0.45 1"/>
  </asset>
  <worldbody>
    <body name="block" pos="0 0 0">
      <geom name="block" type="box" size="0.5 0.5 0.75" pos="1.04 0.5 0.75" material="barrier"
            contype="0" conaffinity="0" group="0"/>
    </body>
    <body name="face" pos="0.27 0.5 0.525">
      <inertial pos="0 0 0" mass="20" diaginertia="2.3 2.1 2.1"/>
      <joint name="face" type="slide" axis="1 0 0"/>
      <geom name="face" type="box" size="0.27 0.5 0.325" material="honeycomb"
            contype="0" conaffinity="0" group="0"/>
    </body>
  </worldbody>
</mujoco>
