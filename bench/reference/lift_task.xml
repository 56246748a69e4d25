<!-- The yardstick of bench/planner_bench.cc: a frozen copy of the lift task and its planning model
     as they were when the receding-horizon benchmark was written (models/phantom_lift/task.xml and
     models/phantom/planning.xml of 2026-12-14). Never edit these two files: ref_fd_ratio divides by
     one mjd_transitionFD of this model at the keyframe "bench" (the object held, 1.52 s into the
     recorded lift of lift_states.csv), so that improvements to the planning model count as gains. -->
<mujoco model="phantom_lift">
  <include file="phantom_planning.xml"/>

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
    <framepos name="tip3" objtype="site" objname="arm3_tip"/>
    <framepos name="grasp0" objtype="site" objname="object_grasp0"/>
    <framepos name="grasp1" objtype="site" objname="object_grasp1"/>
    <framepos name="grasp2" objtype="site" objname="object_grasp2"/>
    <framepos name="grasp3" objtype="site" objname="object_grasp3"/>
  </sensor>

  <custom>
    <text name="task:keyframe" data="home"/>
    <!-- c1: planar distance of the object centre to the target -->
    <text name="cost:planar" data="sensor=object_in_target; components=0 1; norm=smooth_l2; p=0.002; weight=1"/>
    <!-- c2: tilt of the object's axis from vertical, in radians -->
    <text name="cost:tilt" data="sensor=object_axis; norm=smooth_angle; p=0.01; weight=1"/>
    <!-- c3: height error -->
    <text name="cost:height" data="sensor=object_in_target; components=2; norm=smooth_abs; p=0.002; weight=1"/>
    <!-- ct: each fingertip's distance to its target point on the object -->
    <text name="cost:finger0" data="sensor=tip0 - grasp0; norm=smooth_l2; p=0.002; weight=1"/>
    <text name="cost:finger1" data="sensor=tip1 - grasp1; norm=smooth_l2; p=0.002; weight=1"/>
    <text name="cost:finger2" data="sensor=tip2 - grasp2; norm=smooth_l2; p=0.002; weight=1"/>
    <text name="cost:finger3" data="sensor=tip3 - grasp3; norm=smooth_l2; p=0.002; weight=1"/>
    <!-- w_u u'u -->
    <text name="cost:control" data="control; norm=quadratic; weight=0.001"/>

    <numeric name="planner:horizon" data="30"/>
    <!-- sphere-cylinder contacts go through MPR: finite differences need a tight tolerance -->
    <numeric name="planner:mpr_tolerance" data="1e-12"/>
    <!-- differentiate every 4th knot and interpolate: 9 of 31 derivative evaluations -->
    <numeric name="planner:derivative_skip" data="4"/>
  </custom>

  <keyframe>
    <key name="bench" time="1.5199999999999434"
         qpos="0.0088203895303424363 0.72810398096991957 2.0072138609483612 -0.016950487706136334 0.73377970988509644 2.0142701725726351 -0.039500005288055258 0.73209233101842219 2.008747841736247 -0.00074968985874110286 0.55572562918267765 1.8780307645971352 -0.00059763425556116413 0.00077411635234295216 0.10846365873939595 0.99959418447750537 0.012721432239361582 0.0056067174157065315 0.024863552448330505"
         qvel="0.038500911976855103 -0.0099247410182569957 0.033539215486946536 0.043247202294023845 -0.0041909707396486544 -0.029165938059038044 0.011113356666189646 0.001569854312197055 -0.031972850085821923 0.0067953132545846709 -0.010312912421641899 0.015617289030542745 0.0038413628875153629 0.013903139103937416 -0.011750644661666474 0.03854002419491382 -0.028865873003680657 0.11855102728055604"
         mpos="0.2200103161961966 2.4755740205685932e-05 6.603747003891644e-06 -5.0861190750899573e-05 0.22001321315371233 -3.2648261672877102e-05 -0.21999255042964158 8.9887753003201192e-07 -6.8865855324460152e-06 2.760143997239629e-05 -0.29500627585552824 -8.3260790017151543e-06 0 0 0.11"
         mquat="0.00015709011244859289 -0.00048709676096493908 -2.0225213324492989e-06 -0.99999986902766713 0.70724833891739203 -0.00016146154496467653 0.00017157635039407595 -0.70696515585304154 0.99999995536664299 0.00025810011475022347 -3.065343610716759e-05 0.00014734792030159292 0.70726536659926398 -0.00027435248906129673 -0.00048845763699816816 0.70694793821685165 1 0 0 0"/>
  </keyframe>
</mujoco>
