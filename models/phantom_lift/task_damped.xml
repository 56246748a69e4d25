<!-- The lift task with one more term, cv, the object's squared speed (weight 1). It keeps the
     plans from asking for object motion the real fingers cannot deliver before the next plan:
     with 25-40 ms planner latency the plain task's plans shake the object loose. It buys margin
     and costs speed: the lift settles in about 1.8 s instead of 0.6 and the estimate reads a
     little worse (docs/sweep.md: "Levers"). Everything else is task.xml. -->
<mujoco model="phantom_lift_damped">
  <include file="task.xml"/>

  <sensor>
    <framelinvel name="object_velocity" objtype="site" objname="object_center"/>
  </sensor>

  <custom>
    <text name="cost:velocity" data="sensor=object_velocity; norm=quadratic; weight=1"/>
  </custom>
</mujoco>
