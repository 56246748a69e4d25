<!-- The lift task with one more term, cv, the object's squared speed (weight 1). It keeps the
     plans from asking for object motion the real fingers cannot deliver before the next plan:
     with 30-40 ms planner latency the plain task's plans shake the object loose. For a slow
     planner only: it holds more lifts above 32.5 ms of latency and fewer below 25 ms, as the lift
     settles in about 1.8 s instead of 0.6 (docs/sweep.md: "Levers"). Everything else is
     task.xml. -->
<mujoco model="phantom_lift_damped">
  <include file="task.xml"/>

  <sensor>
    <framelinvel name="object_velocity" objtype="site" objname="object_center"/>
  </sensor>

  <custom>
    <text name="cost:velocity" data="sensor=object_velocity; norm=quadratic; weight=1"/>
  </custom>
</mujoco>
