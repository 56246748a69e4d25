<!-- The lifting task of Erez, Kolev, Todorov on a three-arm platform (models/phantom3: three
     Premium 1.0 arms a third of a turn apart): three fingers lift the 200 g cylinder to a target
     and hold it there. Everything but the arms is models/phantom_lift/task.xml's; as there, the
     cost has the form of the paper's eq. 3-7:
       l(x,u) = w_u u'u + w_t ct + c1 + c2 + c3
     c1 planar distance to the target, c2 tilt from vertical, c3 height error, ct the sum of the
     fingertips' distances to their targets on the object. The paper's weights are w_u = 0.001,
     w_t = 0.01; with w_t = 0.01 on this planning model the grip is too weak and the object is
     lost, so this task uses w_t = 3 (below), as the four-arm one does, with the paper's
     w_u = 0.001 (the four-arm task's 0.002 has not been measured on three arms; docs/task-format.md:
     "The lift task and its weights"). -->
<mujoco model="phantom3_lift">
  <include file="../phantom3/planning.xml"/>

  <worldbody>
    <!-- the target: 5 cm above the object's resting centre -->
    <body name="target" mocap="true" pos="0 0 0.11">
      <geom type="sphere" size="0.006" rgba="0.1 0.9 0.2 0.6" contype="0" conaffinity="0" group="2"/>
    </body>
  </worldbody>

  <sensor>
    <framepos name="object_in_target" objtype="site" objname="object_center" reftype="body" refname="target"/>
    <framezaxis name="object_axis" objtype="site" objname="object_center"/>
    <framepos name="tip0" objtype="site" objname="arm0_tip"/>
    <framepos name="tip1" objtype="site" objname="arm1_tip"/>
    <framepos name="tip2" objtype="site" objname="arm2_tip"/>
    <framepos name="grasp0" objtype="site" objname="object_grasp0"/>
    <framepos name="grasp1" objtype="site" objname="object_grasp1"/>
    <framepos name="grasp2" objtype="site" objname="object_grasp2"/>
  </sensor>

  <custom>
    <text name="task:world" data="world.xml"/>
    <text name="task:keyframe" data="home"/>
    <!-- c1: planar distance of the object centre to the target -->
    <text name="cost:planar" data="sensor=object_in_target; components=0 1; norm=smooth_l2; p=0.002; weight=1"/>
    <!-- c2: tilt of the object's axis from vertical, in radians -->
    <text name="cost:tilt" data="sensor=object_axis; norm=smooth_angle; p=0.01; weight=1"/>
    <!-- c3: height error -->
    <text name="cost:height" data="sensor=object_in_target; components=2; norm=smooth_abs; p=0.002; weight=1"/>
    <!-- ct: each fingertip's distance to its target point on the object, at weight 3 (as
         the four-arm task's): three fingers need the firm grip to hold the object on the world
         model (docs/robot.md, "Any number of arms") -->
    <text name="cost:finger0" data="sensor=tip0 - grasp0; norm=smooth_l2; p=0.002; weight=3"/>
    <text name="cost:finger1" data="sensor=tip1 - grasp1; norm=smooth_l2; p=0.002; weight=3"/>
    <text name="cost:finger2" data="sensor=tip2 - grasp2; norm=smooth_l2; p=0.002; weight=3"/>
    <!-- w_u u'u -->
    <text name="cost:control" data="control; norm=quadratic; weight=0.001"/>

    <numeric name="planner:horizon" data="30"/>
    <!-- sphere-cylinder contacts go through MPR: finite differences need a tight tolerance -->
    <numeric name="planner:mpr_tolerance" data="1e-12"/>
    <!-- differentiate every 4th knot and interpolate: 9 of 31 derivative evaluations -->
    <numeric name="planner:derivative_skip" data="4"/>
  </custom>
</mujoco>
