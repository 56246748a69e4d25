<!-- A cart-pole swing-up, written in the same task format as the lift: a task unrelated to
     manipulation, to show the format is general. The pole starts hanging down at rest. -->
<mujoco model="cartpole">
  <compiler angle="degree" autolimits="true"/>
  <option timestep="0.01" integrator="Euler"/>
  <default>
    <joint damping="0.05"/>
    <geom contype="0" conaffinity="0"/>
  </default>
  <worldbody>
    <light pos="0 -1 3" dir="0 0.3 -1"/>
    <geom name="rail" type="capsule" fromto="-1 0 0 1 0 0" size="0.01" rgba="0.5 0.5 0.5 1"/>
    <body name="cart" pos="0 0 0">
      <joint name="slider" type="slide" axis="1 0 0"/>
      <geom name="cart" type="box" size="0.1 0.05 0.04" mass="1" rgba="0.3 0.5 0.8 1"/>
      <body name="pole" pos="0 0 0">
        <joint name="hinge" type="hinge" axis="0 1 0"/>
        <geom name="pole" type="capsule" fromto="0 0 0 0 0 0.6" size="0.02" mass="0.2" rgba="0.85 0.5 0.2 1"/>
        <site name="tip" pos="0 0 0.6" size="0.02"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="push" joint="slider" ctrlrange="-30 30"/>
  </actuator>
  <sensor>
    <framezaxis name="pole_axis" objtype="xbody" objname="pole"/>
    <jointpos name="cart_position" joint="slider"/>
    <jointvel name="cart_velocity" joint="slider"/>
    <jointvel name="pole_velocity" joint="hinge"/>
  </sensor>
  <keyframe>
    <!-- hanging 10 degrees off straight down: straight down is a saddle of the cost -->
    <key name="down" qpos="0 2.967"/>
  </keyframe>
  <custom>
    <text name="task:keyframe" data="down"/>
    <text name="cost:upright" data="sensor=pole_axis; norm=smooth_angle; p=0.05; weight=1"/>
    <text name="cost:centre" data="sensor=cart_position; norm=quadratic; weight=0.05"/>
    <text name="cost:cart_speed" data="sensor=cart_velocity; norm=quadratic; weight=0.01"/>
    <text name="cost:pole_speed" data="sensor=pole_velocity; norm=quadratic; weight=0.005"/>
    <text name="cost:control" data="control; norm=quadratic; weight=0.001"/>
    <numeric name="planner:horizon" data="200"/>
    <numeric name="planner:line_search_steps" data="8"/>
  </custom>
</mujoco>
