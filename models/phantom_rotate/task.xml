<!-- The rotation task: the lift task's terms (models/phantom_lift/task.xml, the paper's eq. 3-7),
     the object's yaw from the target's and its spin. The target is 5 cm above the object's resting
     centre; experiments turn it about the vertical (`turn` events). Every frame reference is the
     target's body frame, `xbody`: `body` is its inertial frame, which the pointer geom turns
     (docs/task-format.md, "The rotation task"). -->
<mujoco model="phantom_rotate">
  <include file="../phantom/planning.xml"/>

  <worldbody>
    <body name="target" mocap="true" pos="0 0 0.11">
      <geom type="sphere" size="0.006" rgba="0.1 0.9 0.2 0.6" contype="0" conaffinity="0" group="2"/>
      <geom type="capsule" fromto="0 0 0 0.05 0 0" size="0.002" rgba="0.1 0.9 0.2 0.6" contype="0" conaffinity="0" group="2"/>
    </body>
  </worldbody>

  <sensor>
    <framepos name="object_in_target" objtype="site" objname="object_center" reftype="xbody" refname="target"/>
    <framezaxis name="object_axis" objtype="site" objname="object_center"/>
    <framexaxis name="object_heading" objtype="site" objname="object_center" reftype="xbody" refname="target"/>
    <frameangvel name="object_spin" objtype="site" objname="object_center"/>
    <framepos name="tip0" objtype="site" objname="arm0_tip"/>
    <framepos name="tip1" objtype="site" objname="arm1_tip"/>
    <framepos name="tip2" objtype="site" objname="arm2_tip"/>
    <framepos name="tip3" objtype="site" objname="arm3_tip"/>
    <framepos name="grasp0" objtype="site" objname="object_grasp0"/>
    <framepos name="grasp1" objtype="site" objname="object_grasp1"/>
    <framepos name="grasp2" objtype="site" objname="object_grasp2"/>
    <framepos name="grasp3" objtype="site" objname="object_grasp3"/>
  </sensor>

  <custom>
    <text name="task:world" data="world.xml"/>
    <text name="task:keyframe" data="home"/>
    <!-- c1, c2, c3 and the fingertip and control terms as in the lift -->
    <text name="cost:planar" data="sensor=object_in_target; components=0 1; norm=smooth_l2; p=0.002; weight=1"/>
    <text name="cost:tilt" data="sensor=object_axis; norm=smooth_angle; p=0.01; weight=1"/>
    <text name="cost:height" data="sensor=object_in_target; components=2; norm=smooth_abs; p=0.002; weight=1"/>
    <!-- smooth_angle of (sin e, cos e) is |e|, e the yaw error in radians -->
    <text name="cost:yaw" data="sensor=object_heading; components=1 0; norm=smooth_angle; p=0.05; weight=0.2"/>
    <!-- the object's spin about the vertical, squared: damps the yaw against the estimate's lag
         (without it the yaw rings at ~5 Hz, +-10 degrees, under 1 mm marker noise) and costs
         0.0004 at the turns' 15 degrees per second -->
    <text name="cost:spin" data="sensor=object_spin; components=2; norm=quadratic; weight=0.006"/>
    <text name="cost:finger0" data="sensor=tip0 - grasp0; norm=smooth_l2; p=0.002; weight=3"/>
    <text name="cost:finger1" data="sensor=tip1 - grasp1; norm=smooth_l2; p=0.002; weight=3"/>
    <text name="cost:finger2" data="sensor=tip2 - grasp2; norm=smooth_l2; p=0.002; weight=3"/>
    <text name="cost:finger3" data="sensor=tip3 - grasp3; norm=smooth_l2; p=0.002; weight=3"/>
    <text name="cost:control" data="control; norm=quadratic; weight=0.002"/>

    <!-- the lift's planner settings -->
    <numeric name="planner:horizon" data="30"/>
    <numeric name="planner:mpr_tolerance" data="1e-12"/>
    <numeric name="planner:derivative_skip" data="4"/>
  </custom>
</mujoco>
