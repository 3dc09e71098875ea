<!--
  Unitree A1 quadruped, written for quadlab from the numbers in A1_FACTS.md.
  Frames: x forward, y left, z up. Legs FR, FL, RR, RL; each leg has hip (abduction, x),
  thigh (y) and calf (y) joints driven by torque motors limited to +-33.5 N m.
  Inertials are explicit (trunk 4.713 kg; hip 0.696, thigh 1.013, calf+foot 0.226 kg per
  leg; total 12.453 kg). Only the foot spheres and the trunk box collide with the floor:
  robot collision geoms are contype=2 conaffinity=1, so they touch a floor with contype=1
  but never each other; every other geom is visual only.
-->
<mujoco model="a1">
  <compiler angle="radian" autolimits="true"/>

  <option timestep="0.002" integrator="Euler" cone="elliptic" solver="Newton" iterations="50"
          tolerance="1e-10" gravity="0 0 -9.81"/>

  <default>
    <default class="a1">
      <joint type="hinge" damping="1" armature="0.01" frictionloss="0.2" limited="true"/>
      <geom contype="0" conaffinity="0" group="1"/>
      <default class="hip">
        <joint axis="1 0 0" range="-0.8029 0.8029"/>
      </default>
      <default class="thigh">
        <joint axis="0 1 0" range="-1.0472 4.1888"/>
      </default>
      <default class="calf">
        <joint axis="0 1 0" range="-2.6965 -0.9163"/>
      </default>
      <default class="visual">
        <geom contype="0" conaffinity="0" group="1" density="0"/>
      </default>
      <default class="foot">
        <geom type="sphere" size="0.02" contype="2" conaffinity="1" condim="3" friction="0.8 0.02 0.01"
              group="3" density="0" rgba="0.1 0.1 0.1 1"/>
      </default>
      <default class="a1_motor">
        <motor gear="1" ctrlrange="-33.5 33.5" ctrllimited="true"/>
      </default>
    </default>
  </default>

  <worldbody>
    <body name="trunk" pos="0 0 0.27" childclass="a1">
      <freejoint name="trunk_free"/>
      <inertial pos="0 0.0041 -0.0005" mass="4.713" diaginertia="0.01585 0.0378 0.04565"/>
      <geom name="trunk" type="box" size="0.1335 0.097 0.057" contype="2" conaffinity="1" condim="3"
            friction="0.8 0.02 0.01" density="0" rgba="0.75 0.75 0.78 1"/>
      <site name="imu" pos="0 0 0" size="0.01"/>
      <body name="FR_hip" pos="0.1830 -0.0470 0">
        <inertial pos="-0.0033 0.0006 0" mass="0.696" diaginertia="8.08e-4 5.53e-4 4.69e-4"/>
        <joint name="FR_hip_joint" class="hip"/>
        <geom class="visual" type="cylinder" size="0.046 0.02" quat="0.7071068 0.7071068 0 0" rgba="0.35 0.35 0.38 1"/>
        <body name="FR_thigh" pos="0 -0.08505 0">
          <inertial pos="-0.0032 0.0223 -0.0273" mass="1.013" diaginertia="5.56e-3 5.14e-3 1.34e-3"/>
          <joint name="FR_thigh_joint" class="thigh"/>
          <geom class="visual" type="capsule" fromto="0 0 0 0 0 -0.2" size="0.022" rgba="0.55 0.55 0.6 1"/>
          <body name="FR_calf" pos="0 0 -0.2">
            <inertial pos="0.0047 0 -0.132" mass="0.226" diaginertia="3.40e-3 3.39e-3 3.5e-5"/>
            <joint name="FR_calf_joint" class="calf"/>
            <geom class="visual" type="capsule" fromto="0 0 0 0 0 -0.18" size="0.013" rgba="0.2 0.2 0.22 1"/>
            <geom name="FR_foot" class="foot" pos="0 0 -0.2"/>
            <site name="FR_foot" pos="0 0 -0.2" size="0.022" rgba="0.9 0.4 0.1 0.5"/>
          </body>
        </body>
      </body>
      <body name="FL_hip" pos="0.1830 0.0470 0">
        <inertial pos="-0.0033 -0.0006 0" mass="0.696" diaginertia="8.08e-4 5.53e-4 4.69e-4"/>
        <joint name="FL_hip_joint" class="hip"/>
        <geom class="visual" type="cylinder" size="0.046 0.02" quat="0.7071068 0.7071068 0 0" rgba="0.35 0.35 0.38 1"/>
        <body name="FL_thigh" pos="0 0.08505 0">
          <inertial pos="-0.0032 -0.0223 -0.0273" mass="1.013" diaginertia="5.56e-3 5.14e-3 1.34e-3"/>
          <joint name="FL_thigh_joint" class="thigh"/>
          <geom class="visual" type="capsule" fromto="0 0 0 0 0 -0.2" size="0.022" rgba="0.55 0.55 0.6 1"/>
          <body name="FL_calf" pos="0 0 -0.2">
            <inertial pos="0.0047 0 -0.132" mass="0.226" diaginertia="3.40e-3 3.39e-3 3.5e-5"/>
            <joint name="FL_calf_joint" class="calf"/>
            <geom class="visual" type="capsule" fromto="0 0 0 0 0 -0.18" size="0.013" rgba="0.2 0.2 0.22 1"/>
            <geom name="FL_foot" class="foot" pos="0 0 -0.2"/>
            <site name="FL_foot" pos="0 0 -0.2" size="0.022" rgba="0.9 0.4 0.1 0.5"/>
          </body>
        </body>
      </body>
      <body name="RR_hip" pos="-0.1830 -0.0470 0">
        <inertial pos="-0.0033 0.0006 0" mass="0.696" diaginertia="8.08e-4 5.53e-4 4.69e-4"/>
        <joint name="RR_hip_joint" class="hip"/>
        <geom class="visual" type="cylinder" size="0.046 0.02" quat="0.7071068 0.7071068 0 0" rgba="0.35 0.35 0.38 1"/>
        <body name="RR_thigh" pos="0 -0.08505 0">
          <inertial pos="-0.0032 0.0223 -0.0273" mass="1.013" diaginertia="5.56e-3 5.14e-3 1.34e-3"/>
          <joint name="RR_thigh_joint" class="thigh"/>
          <geom class="visual" type="capsule" fromto="0 0 0 0 0 -0.2" size="0.022" rgba="0.55 0.55 0.6 1"/>
          <body name="RR_calf" pos="0 0 -0.2">
            <inertial pos="0.0047 0 -0.132" mass="0.226" diaginertia="3.40e-3 3.39e-3 3.5e-5"/>
            <joint name="RR_calf_joint" class="calf"/>
            <geom class="visual" type="capsule" fromto="0 0 0 0 0 -0.18" size="0.013" rgba="0.2 0.2 0.22 1"/>
            <geom name="RR_foot" class="foot" pos="0 0 -0.2"/>
            <site name="RR_foot" pos="0 0 -0.2" size="0.022" rgba="0.9 0.4 0.1 0.5"/>
          </body>
        </body>
      </body>
      <body name="RL_hip" pos="-0.1830 0.0470 0">
        <inertial pos="-0.0033 -0.0006 0" mass="0.696" diaginertia="8.08e-4 5.53e-4 4.69e-4"/>
        <joint name="RL_hip_joint" class="hip"/>
        <geom class="visual" type="cylinder" size="0.046 0.02" quat="0.7071068 0.7071068 0 0" rgba="0.35 0.35 0.38 1"/>
        <body name="RL_thigh" pos="0 0.08505 0">
          <inertial pos="-0.0032 -0.0223 -0.0273" mass="1.013" diaginertia="5.56e-3 5.14e-3 1.34e-3"/>
          <joint name="RL_thigh_joint" class="thigh"/>
          <geom class="visual" type="capsule" fromto="0 0 0 0 0 -0.2" size="0.022" rgba="0.55 0.55 0.6 1"/>
          <body name="RL_calf" pos="0 0 -0.2">
            <inertial pos="0.0047 0 -0.132" mass="0.226" diaginertia="3.40e-3 3.39e-3 3.5e-5"/>
            <joint name="RL_calf_joint" class="calf"/>
            <geom class="visual" type="capsule" fromto="0 0 0 0 0 -0.18" size="0.013" rgba="0.2 0.2 0.22 1"/>
            <geom name="RL_foot" class="foot" pos="0 0 -0.2"/>
            <site name="RL_foot" pos="0 0 -0.2" size="0.022" rgba="0.9 0.4 0.1 0.5"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <motor name="FR_hip" joint="FR_hip_joint" class="a1_motor"/>
    <motor name="FR_thigh" joint="FR_thigh_joint" class="a1_motor"/>
    <motor name="FR_calf" joint="FR_calf_joint" class="a1_motor"/>
    <motor name="FL_hip" joint="FL_hip_joint" class="a1_motor"/>
    <motor name="FL_thigh" joint="FL_thigh_joint" class="a1_motor"/>
    <motor name="FL_calf" joint="FL_calf_joint" class="a1_motor"/>
    <motor name="RR_hip" joint="RR_hip_joint" class="a1_motor"/>
    <motor name="RR_thigh" joint="RR_thigh_joint" class="a1_motor"/>
    <motor name="RR_calf" joint="RR_calf_joint" class="a1_motor"/>
    <motor name="RL_hip" joint="RL_hip_joint" class="a1_motor"/>
    <motor name="RL_thigh" joint="RL_thigh_joint" class="a1_motor"/>
    <motor name="RL_calf" joint="RL_calf_joint" class="a1_motor"/>
  </actuator>

  <!-- What the robot measures of itself (read by estimator.kind = "kf"): an IMU at the
       trunk origin, an encoder and a velocity reading per joint, a force sensor per foot. -->
  <sensor>
    <framequat name="imu_orientation" objtype="site" objname="imu"/>
    <gyro name="imu_gyro" site="imu"/>
    <accelerometer name="imu_accelerometer" site="imu"/>
    <jointpos name="FR_hip_pos" joint="FR_hip_joint"/>
    <jointpos name="FR_thigh_pos" joint="FR_thigh_joint"/>
    <jointpos name="FR_calf_pos" joint="FR_calf_joint"/>
    <jointpos name="FL_hip_pos" joint="FL_hip_joint"/>
    <jointpos name="FL_thigh_pos" joint="FL_thigh_joint"/>
    <jointpos name="FL_calf_pos" joint="FL_calf_joint"/>
    <jointpos name="RR_hip_pos" joint="RR_hip_joint"/>
    <jointpos name="RR_thigh_pos" joint="RR_thigh_joint"/>
    <jointpos name="RR_calf_pos" joint="RR_calf_joint"/>
    <jointpos name="RL_hip_pos" joint="RL_hip_joint"/>
    <jointpos name="RL_thigh_pos" joint="RL_thigh_joint"/>
    <jointpos name="RL_calf_pos" joint="RL_calf_joint"/>
    <jointvel name="FR_hip_vel" joint="FR_hip_joint"/>
    <jointvel name="FR_thigh_vel" joint="FR_thigh_joint"/>
    <jointvel name="FR_calf_vel" joint="FR_calf_joint"/>
    <jointvel name="FL_hip_vel" joint="FL_hip_joint"/>
    <jointvel name="FL_thigh_vel" joint="FL_thigh_joint"/>
    <jointvel name="FL_calf_vel" joint="FL_calf_joint"/>
    <jointvel name="RR_hip_vel" joint="RR_hip_joint"/>
    <jointvel name="RR_thigh_vel" joint="RR_thigh_joint"/>
    <jointvel name="RR_calf_vel" joint="RR_calf_joint"/>
    <jointvel name="RL_hip_vel" joint="RL_hip_joint"/>
    <jointvel name="RL_thigh_vel" joint="RL_thigh_joint"/>
    <jointvel name="RL_calf_vel" joint="RL_calf_joint"/>
    <touch name="FR_foot_force" site="FR_foot"/>
    <touch name="FL_foot_force" site="FL_foot"/>
    <touch name="RR_foot_force" site="RR_foot"/>
    <touch name="RL_foot_force" site="RL_foot"/>
  </sensor>

  <keyframe>
    <key name="stand" qpos="0 0 0.2687 1 0 0 0 0 0.9 -1.8 0 0.9 -1.8 0 0.9 -1.8 0 0.9 -1.8" ctrl="0 0 0 0 0 0 0 0 0 0 0 0"/>
  </keyframe>
</mujoco>
