<!-- The world the rotation task runs in: the platform's world variant (real masses, stiff
     contacts, 1 ms step) with the task's target body, whose orientation shows the yaw asked for. -->
<mujoco model="phantom_rotate_world">
  <include file="../phantom/world.xml"/>
  <worldbody>
    <body name="target" mocap="true" pos="0 0 0.11">
      <geom type="sphere" size="0.006" rgba="0.1 0.9 0.2 0.6" contype="0" conaffinity="0" group="2"/>
      <geom type="capsule" fromto="0 0 0 0.05 0 0" size="0.002" rgba="0.1 0.9 0.2 0.6" contype="0" conaffinity="0" group="2"/>
    </body>
  </worldbody>
</mujoco>
