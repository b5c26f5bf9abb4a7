<!-- go-class: a revolute-knee quadruped of the Unitree Go1 class (pinnpc), written in the style
     of the published MJCF collections with primitive geoms only: Unitree's names (trunk,
     <leg>_hip / _thigh / _calf bodies, <leg>_hip_joint ..., <leg>_foot; legs FL, FR, RL, RR),
     mapped to pinnpc's by go-class.robot.yaml; soft feet (solimp / solref: tens of mm of
     penetration under load), joint damping, dry friction and rotor armature, the trunk's CoM
     off the torso origin. Dimensions, masses, joint ranges and motor limits are the Go1's
     public figures (trunk 0.376 x 0.0935 x 0.114 m and 5.204 kg, hips at (+-0.1881, +-0.04675) m,
     thigh offset 0.08 m, thigh and calf 0.213 m, hip / thigh motors 23.7 N m, knee 35.55 N m,
     HAA +-0.863, HFE -0.686..4.501, KFE -2.818..-0.888 rad); 12.98 kg. docs/robots.md. -->
<mujoco model="go-class">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.001" integrator="Euler" cone="elliptic" impratio="100" gravity="0 0 -9.81"/>
  <size nkey="1"/>

  <default>
    <default class="hip">
      <joint type="hinge" damping="0.5" frictionloss="0.2" armature="0.01" range="-0.863 0.863"/>
    </default>
    <default class="thigh">
      <joint type="hinge" damping="0.5" frictionloss="0.2" armature="0.01" range="-0.686 4.501"/>
    </default>
    <default class="calf">
      <joint type="hinge" damping="0.5" frictionloss="0.3" armature="0.025" range="-2.818 -0.888"/>
    </default>
    <default class="visual">
      <geom contype="0" conaffinity="0" group="1" rgba="0.25 0.25 0.3 1"/>
    </default>
    <default class="foot">
      <!-- a soft rubber foot: the impedance rises from 0.005 at first touch to 0.99 at 80 mm of
           penetration, so a loaded foot sinks tens of mm (MuJoCo's soft contact) -->
      <geom type="sphere" size="0.02" contype="1" conaffinity="0" condim="3"
            friction="0.8 0.02 0.01" solref="0.02 1" solimp="0.005 0.99 0.08 0.5 2"
            rgba="0.1 0.1 0.1 1"/>
    </default>
  </default>

  <worldbody>
    <light pos="0 0 3" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="50 50 0.1" contype="0" conaffinity="1" condim="3"
          friction="1.0 0.005 0.0001" rgba="0.8 0.8 0.8 1"/>
    <body name="trunk" pos="0 0 0.284806">
      <freejoint name="floating_base"/>
      <inertial pos="0.0116 0.0044 0.0001" mass="5.204" diaginertia="0.0168 0.0630 0.0717"/>
      <geom name="trunk" type="box" size="0.1881 0.04675 0.057" contype="1" conaffinity="0"
            rgba="0.5 0.5 0.55 1"/>
      <site name="imu" pos="0 0 0"/>
      <body name="payload" pos="0 0 0">
        <inertial pos="0 0 0" mass="0" diaginertia="0 0 0"/>
      </body>
      <body name="FL_hip" pos="0.1881 0.04675 0">
        <inertial pos="-0.005657 0.008752 -0.000102" mass="0.68" diaginertia="0.000334 0.000619 0.000401"/>
        <joint name="FL_hip_joint" class="hip" axis="1 0 0"/>
        <geom class="visual" type="cylinder" size="0.046 0.02" euler="1.5707963 0 0"/>
        <body name="FL_thigh" pos="0 0.08 0">
          <inertial pos="-0.003342 -0.018054 -0.033451" mass="1.009" diaginertia="0.004432 0.004486 0.000740"/>
          <joint name="FL_thigh_joint" class="thigh" axis="0 1 0"/>
          <geom class="visual" type="capsule" size="0.017" fromto="0 0 0 0 0 -0.213"/>
          <body name="FL_calf" pos="0 0 -0.213">
            <inertial pos="0.005 0 -0.132" mass="0.256" diaginertia="0.00127 0.00128 0.00003"/>
            <joint name="FL_calf_joint" class="calf" axis="0 1 0"/>
            <geom class="visual" type="capsule" size="0.011" fromto="0 0 0 0 0 -0.193"/>
            <geom name="FL_foot" class="foot" pos="0 0 -0.213"/>
          </body>
        </body>
      </body>
      <body name="FR_hip" pos="0.1881 -0.04675 0">
        <inertial pos="-0.005657 -0.008752 -0.000102" mass="0.68" diaginertia="0.000334 0.000619 0.000401"/>
        <joint name="FR_hip_joint" class="hip" axis="1 0 0"/>
        <geom class="visual" type="cylinder" size="0.046 0.02" euler="1.5707963 0 0"/>
        <body name="FR_thigh" pos="0 -0.08 0">
          <inertial pos="-0.003342 0.018054 -0.033451" mass="1.009" diaginertia="0.004432 0.004486 0.000740"/>
          <joint name="FR_thigh_joint" class="thigh" axis="0 1 0"/>
          <geom class="visual" type="capsule" size="0.017" fromto="0 0 0 0 0 -0.213"/>
          <body name="FR_calf" pos="0 0 -0.213">
            <inertial pos="0.005 0 -0.132" mass="0.256" diaginertia="0.00127 0.00128 0.00003"/>
            <joint name="FR_calf_joint" class="calf" axis="0 1 0"/>
            <geom class="visual" type="capsule" size="0.011" fromto="0 0 0 0 0 -0.193"/>
            <geom name="FR_foot" class="foot" pos="0 0 -0.213"/>
          </body>
        </body>
      </body>
      <body name="RL_hip" pos="-0.1881 0.04675 0">
        <inertial pos="0.005657 0.008752 -0.000102" mass="0.68" diaginertia="0.000334 0.000619 0.000401"/>
        <joint name="RL_hip_joint" class="hip" axis="1 0 0"/>
        <geom class="visual" type="cylinder" size="0.046 0.02" euler="1.5707963 0 0"/>
        <body name="RL_thigh" pos="0 0.08 0">
          <inertial pos="-0.003342 -0.018054 -0.033451" mass="1.009" diaginertia="0.004432 0.004486 0.000740"/>
          <joint name="RL_thigh_joint" class="thigh" axis="0 1 0"/>
          <geom class="visual" type="capsule" size="0.017" fromto="0 0 0 0 0 -0.213"/>
          <body name="RL_calf" pos="0 0 -0.213">
            <inertial pos="0.005 0 -0.132" mass="0.256" diaginertia="0.00127 0.00128 0.00003"/>
            <joint name="RL_calf_joint" class="calf" axis="0 1 0"/>
            <geom class="visual" type="capsule" size="0.011" fromto="0 0 0 0 0 -0.193"/>
            <geom name="RL_foot" class="foot" pos="0 0 -0.213"/>
          </body>
        </body>
      </body>
      <body name="RR_hip" pos="-0.1881 -0.04675 0">
        <inertial pos="0.005657 -0.008752 -0.000102" mass="0.68" diaginertia="0.000334 0.000619 0.000401"/>
        <joint name="RR_hip_joint" class="hip" axis="1 0 0"/>
        <geom class="visual" type="cylinder" size="0.046 0.02" euler="1.5707963 0 0"/>
        <body name="RR_thigh" pos="0 -0.08 0">
          <inertial pos="-0.003342 0.018054 -0.033451" mass="1.009" diaginertia="0.004432 0.004486 0.000740"/>
          <joint name="RR_thigh_joint" class="thigh" axis="0 1 0"/>
          <geom class="visual" type="capsule" size="0.017" fromto="0 0 0 0 0 -0.213"/>
          <body name="RR_calf" pos="0 0 -0.213">
            <inertial pos="0.005 0 -0.132" mass="0.256" diaginertia="0.00127 0.00128 0.00003"/>
            <joint name="RR_calf_joint" class="calf" axis="0 1 0"/>
            <geom class="visual" type="capsule" size="0.011" fromto="0 0 0 0 0 -0.193"/>
            <geom name="RR_foot" class="foot" pos="0 0 -0.213"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <motor name="FL_hip" joint="FL_hip_joint" gear="1" ctrlrange="-23.7 23.7"/>
    <motor name="FL_thigh" joint="FL_thigh_joint" gear="1" ctrlrange="-23.7 23.7"/>
    <motor name="FL_calf" joint="FL_calf_joint" gear="1" ctrlrange="-35.55 35.55"/>
    <motor name="FR_hip" joint="FR_hip_joint" gear="1" ctrlrange="-23.7 23.7"/>
    <motor name="FR_thigh" joint="FR_thigh_joint" gear="1" ctrlrange="-23.7 23.7"/>
    <motor name="FR_calf" joint="FR_calf_joint" gear="1" ctrlrange="-35.55 35.55"/>
    <motor name="RL_hip" joint="RL_hip_joint" gear="1" ctrlrange="-23.7 23.7"/>
    <motor name="RL_thigh" joint="RL_thigh_joint" gear="1" ctrlrange="-23.7 23.7"/>
    <motor name="RL_calf" joint="RL_calf_joint" gear="1" ctrlrange="-35.55 35.55"/>
    <motor name="RR_hip" joint="RR_hip_joint" gear="1" ctrlrange="-23.7 23.7"/>
    <motor name="RR_thigh" joint="RR_thigh_joint" gear="1" ctrlrange="-23.7 23.7"/>
    <motor name="RR_calf" joint="RR_calf_joint" gear="1" ctrlrange="-35.55 35.55"/>
  </actuator>

  <sensor>
    <framequat name="imu_quat" objtype="site" objname="imu"/>
    <gyro name="imu_gyro" site="imu"/>
    <accelerometer name="imu_acc" site="imu"/>
  </sensor>

  <keyframe>
    <!-- standing: thighs 0.9 rad, calves -1.8 rad (each foot under its thigh joint), base
         2 x 0.213 cos 0.9 + 0.02 = 0.284806 m, level: the feet touch the floor -->
    <key name="home" qpos="0 0 0.284806 1 0 0 0 0 0.9 -1.8 0 0.9 -1.8 0 0.9 -1.8 0 0.9 -1.8"/>
  </keyframe>
</mujoco>
