<!-- A test task: a 1 kg slider pushed by a motor follows a mocap target along its axis (x). With
     the target still the plan stays by it; moving, the plan meets it where it will be. Used by
     tests/planners/moving_target_test.cc and tests/python/test_planner.py. -->
<mujoco model="follower">
  <compiler autolimits="true"/>
  <option timestep="0.01"/>
  <worldbody>
    <body name="target" mocap="true" pos="0 0 0">
      <site name="target" size="0.01"/>
    </body>
    <body name="cart">
      <joint name="slider" type="slide" axis="1 0 0" damping="0.1"/>
      <geom type="box" size="0.02 0.02 0.02" mass="1" contype="0" conaffinity="0"/>
      <site name="cart" size="0.01"/>
    </body>
  </worldbody>
  <actuator>
    <motor joint="slider" ctrlrange="-20 20"/>
  </actuator>
  <sensor>
    <framepos name="cart" objtype="site" objname="cart"/>
    <framepos name="target" objtype="site" objname="target"/>
  </sensor>
  <custom>
    <text name="cost:follow" data="sensor=cart - target; components=0; norm=quadratic; weight=100"/>
    <text name="cost:control" data="control; norm=quadratic; weight=0.0001"/>
    <numeric name="planner:horizon" data="30"/>
  </custom>
</mujoco>
