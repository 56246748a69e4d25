<!-- The world the three-arm lifting task runs in: the three-arm platform's world variant (real masses, stiff
     contacts, 1 ms step) with the same target body, so logs and videos show it. -->
<mujoco model="phantom3_lift_world">
  <include file="../phantom3/world.xml"/>
  <worldbody>
    <body name="target" mocap="true" pos="0 0 0.11">
      <geom type="sphere" size="0.006" rgba="0.1 0.9 0.2 0.6" contype="0" conaffinity="0" group="2"/>
    </body>
  </worldbody>
</mujoco>
