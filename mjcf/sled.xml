<!-- Sled: a seat base drawn under the occupant model. The sled test is solved in the
     sled's frame, so the sled is fixed in this model; its prescribed pulse acts on
     the occupant masses as an inertial force. -->
<mujoco model="mjcrash-sled">
  <asset>
    <material name="sled" rgba="0.45 0.45 0.50 1"/>
  </asset>
  <worldbody>
    <body name="sled" pos="0 0 0">
      <geom name="sled_deck" type="box" size="1.0 0.4 0.05" pos="-0.8 0 0.3" material="sled"
            contype="0" conaffinity="0" group="0"/>
    </body>
  </worldbody>
</mujoco>
