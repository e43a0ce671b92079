<!-- mjcrash world: integration options, visual defaults and the ground.
     Euler (semi-implicit) with Euler damping disabled: every element force, tendon
     dampers included, is evaluated at the start of the step, which the energy
     ledger and the reference laws assume. Gravity is off: 1-D crash dynamics
     along the vehicles' axes do not feel it. -->
<mujoco model="mjcrash">
  <compiler angle="radian" inertiafromgeom="false" autolimits="true"/>
  <option timestep="1e-5" integrator="Euler" gravity="0 0 0">
    <flag eulerdamp="disable" contact="disable"/>
  </option>
  <visual>
    <headlight ambient="0.35 0.35 0.35" diffuse="0.6 0.6 0.6"/>
    <global offwidth="1600" offheight="900"/>
  </visual>
  <asset>
    <material name="mass" rgba="0.20 0.45 0.80 1"/>
    <material name="interface" rgba="0.95 0.60 0.10 1"/>
    <material name="ground" rgba="0.55 0.57 0.58 1"/>
    <material name="rigid" rgba="0.35 0.35 0.38 1"/>
  </asset>
  <default>
    <geom contype="0" conaffinity="0" group="1"/>
    <joint armature="0" damping="0"/>
  </default>
  <worldbody>
    <geom name="ground" type="plane" size="20 10 0.1" pos="0 0 0" material="ground" group="0"/>
  </worldbody>
</mujoco>
