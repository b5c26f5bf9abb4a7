<!-- A revolute-knee quadruped of the Unitree A1 class (pinnpc), primitive geoms only.
     Dimensions, masses, joint ranges and motor torques from the A1's public specification
     (trunk 0.267 x 0.194 x 0.114 m; hips at (+-0.183, +-0.047) m; thigh offset 0.085 m; thigh
     and calf 0.2 m; 33.5 N m per joint; joint ranges HAA +-0.80, HFE -1.05..4.19, KFE
     -2.70..-0.92 rad); 12.45 kg. docs/robots.md lists every value and its source.
     pinnpc's names (docs/robot.md): bodies torso, payload, <L>_hip, <L>_thigh, <L>_shank;
     joints and their motors <L>_HAA, <L>_HFE, <L>_KFE (the knee a hinge about y); feet
     <L>_foot; site imu with framequat, gyro, accelerometer; keyframe stand. -->
<mujoco model="revolute">
  <compiler angle="radian" autolimits="true" inertiafromgeom="auto"/>
  <option timestep="0.001" integrator="Euler" cone="elliptic" impratio="100" gravity="0 0 -9.81"/>
  <size nkey="1"/>

  <default>
    <default class="haa">
      <joint type="hinge" damping="0.1" armature="0.01" range="-0.802 0.802"/>
    </default>
    <default class="hfe">
      <joint type="hinge" damping="0.1" armature="0.01" range="-1.047 4.189"/>
    </default>
    <default class="kfe">
      <joint type="hinge" damping="0.1" armature="0.02" range="-2.697 -0.916"/>
    </default>
    <default class="visual">
      <geom contype="0" conaffinity="0" group="1" rgba="0.3 0.3 0.35 1"/>
    </default>
    <default class="foot">
      <geom type="sphere" size="0.02" contype="1" conaffinity="0" condim="3"
            friction="1.0 0.005 0.0001" solref="0.005 1" solimp="0.9 0.99 0.001"
            rgba="0.1 0.1 0.1 1"/>
    </default>
  </default>

  <worldbody>
    <light pos="0 0 3" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="50 50 0.1" contype="0" conaffinity="1" condim="3"
          friction="1.0 0.005 0.0001" rgba="0.8 0.8 0.8 1"/>
    <body name="torso" pos="0 0 0.3">
      <freejoint name="root"/>
      <inertial pos="0 0 0" mass="4.713" diaginertia="0.01683993 0.056579028 0.064713601"/>
      <geom name="torso" type="box" size="0.1335 0.097 0.057" contype="1" conaffinity="0"
            rgba="0.6 0.45 0.2 1"/>
      <site name="imu" pos="0 0 0"/>
      <body name="payload" pos="0 0 0">
        <inertial pos="0 0 0" mass="0" diaginertia="0 0 0"/>
      </body>
      <body name="LF_hip" pos="0.183 0.047 0">
        <inertial pos="-0.0033 0.0008 0" mass="0.696" diaginertia="0.000469 0.000807 0.000553"/>
        <joint name="LF_HAA" class="haa" axis="1 0 0"/>
        <geom class="visual" type="cylinder" size="0.046 0.02" euler="1.5707963 0 0"/>
        <body name="LF_thigh" pos="0 0.08505 0">
          <inertial pos="-0.003 -0.022 -0.027" mass="1.013" diaginertia="0.005529 0.005139 0.001367"/>
          <joint name="LF_HFE" class="hfe" axis="0 1 0"/>
          <geom class="visual" type="capsule" size="0.018" fromto="0 0 0 0 0 -0.2"/>
          <body name="LF_shank" pos="0 0 -0.2">
            <inertial pos="0.0067 0 -0.12" mass="0.226" diaginertia="0.00296 0.00297 0.000035"/>
            <joint name="LF_KFE" class="kfe" axis="0 1 0"/>
            <geom class="visual" type="capsule" size="0.012" fromto="0 0 0 0 0 -0.18"/>
            <geom name="LF_foot" class="foot" pos="0 0 -0.2"/>
          </body>
        </body>
      </body>
      <body name="RF_hip" pos="0.183 -0.047 0">
        <inertial pos="-0.0033 -0.0008 0" mass="0.696" diaginertia="0.000469 0.000807 0.000553"/>
        <joint name="RF_HAA" class="haa" axis="1 0 0"/>
        <geom class="visual" type="cylinder" size="0.046 0.02" euler="1.5707963 0 0"/>
        <body name="RF_thigh" pos="0 -0.08505 0">
          <inertial pos="-0.003 0.022 -0.027" mass="1.013" diaginertia="0.005529 0.005139 0.001367"/>
          <joint name="RF_HFE" class="hfe" axis="0 1 0"/>
          <geom class="visual" type="capsule" size="0.018" fromto="0 0 0 0 0 -0.2"/>
          <body name="RF_shank" pos="0 0 -0.2">
            <inertial pos="0.0067 0 -0.12" mass="0.226" diaginertia="0.00296 0.00297 0.000035"/>
            <joint name="RF_KFE" class="kfe" axis="0 1 0"/>
            <geom class="visual" type="capsule" size="0.012" fromto="0 0 0 0 0 -0.18"/>
            <geom name="RF_foot" class="foot" pos="0 0 -0.2"/>
          </body>
        </body>
      </body>
      <body name="LH_hip" pos="-0.183 0.047 0">
        <inertial pos="0.0033 0.0008 0" mass="0.696" diaginertia="0.000469 0.000807 0.000553"/>
        <joint name="LH_HAA" class="haa" axis="1 0 0"/>
        <geom class="visual" type="cylinder" size="0.046 0.02" euler="1.5707963 0 0"/>
        <body name="LH_thigh" pos="0 0.08505 0">
          <inertial pos="-0.003 -0.022 -0.027" mass="1.013" diaginertia="0.005529 0.005139 0.001367"/>
          <joint name="LH_HFE" class="hfe" axis="0 1 0"/>
          <geom class="visual" type="capsule" size="0.018" fromto="0 0 0 0 0 -0.2"/>
          <body name="LH_shank" pos="0 0 -0.2">
            <inertial pos="0.0067 0 -0.12" mass="0.226" diaginertia="0.00296 0.00297 0.000035"/>
            <joint name="LH_KFE" class="kfe" axis="0 1 0"/>
            <geom class="visual" type="capsule" size="0.012" fromto="0 0 0 0 0 -0.18"/>
            <geom name="LH_foot" class="foot" pos="0 0 -0.2"/>
          </body>
        </body>
      </body>
      <body name="RH_hip" pos="-0.183 -0.047 0">
        <inertial pos="0.0033 -0.0008 0" mass="0.696" diaginertia="0.000469 0.000807 0.000553"/>
        <joint name="RH_HAA" class="haa" axis="1 0 0"/>
        <geom class="visual" type="cylinder" size="0.046 0.02" euler="1.5707963 0 0"/>
        <body name="RH_thigh" pos="0 -0.08505 0">
          <inertial pos="-0.003 0.022 -0.027" mass="1.013" diaginertia="0.005529 0.005139 0.001367"/>
          <joint name="RH_HFE" class="hfe" axis="0 1 0"/>
          <geom class="visual" type="capsule" size="0.018" fromto="0 0 0 0 0 -0.2"/>
          <body name="RH_shank" pos="0 0 -0.2">
            <inertial pos="0.0067 0 -0.12" mass="0.226" diaginertia="0.00296 0.00297 0.000035"/>
            <joint name="RH_KFE" class="kfe" axis="0 1 0"/>
            <geom class="visual" type="capsule" size="0.012" fromto="0 0 0 0 0 -0.18"/>
            <geom name="RH_foot" class="foot" pos="0 0 -0.2"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <motor name="LF_HAA" joint="LF_HAA" gear="1" ctrlrange="-33.5 33.5"/>
    <motor name="LF_HFE" joint="LF_HFE" gear="1" ctrlrange="-33.5 33.5"/>
    <motor name="LF_KFE" joint="LF_KFE" gear="1" ctrlrange="-33.5 33.5"/>
    <motor name="RF_HAA" joint="RF_HAA" gear="1" ctrlrange="-33.5 33.5"/>
    <motor name="RF_HFE" joint="RF_HFE" gear="1" ctrlrange="-33.5 33.5"/>
    <motor name="RF_KFE" joint="RF_KFE" gear="1" ctrlrange="-33.5 33.5"/>
    <motor name="LH_HAA" joint="LH_HAA" gear="1" ctrlrange="-33.5 33.5"/>
    <motor name="LH_HFE" joint="LH_HFE" gear="1" ctrlrange="-33.5 33.5"/>
    <motor name="LH_KFE" joint="LH_KFE" gear="1" ctrlrange="-33.5 33.5"/>
    <motor name="RH_HAA" joint="RH_HAA" gear="1" ctrlrange="-33.5 33.5"/>
    <motor name="RH_HFE" joint="RH_HFE" gear="1" ctrlrange="-33.5 33.5"/>
    <motor name="RH_KFE" joint="RH_KFE" gear="1" ctrlrange="-33.5 33.5"/>
  </actuator>

  <sensor>
    <framequat name="imu_quat" objtype="site" objname="imu"/>
    <gyro name="imu_gyro" site="imu"/>
    <accelerometer name="imu_acc" site="imu"/>
  </sensor>

  <keyframe>
    <!-- standing: base 0.3 m, the foot under the HFE axis (2 x 0.2 cos 0.795399 + 0.02 = 0.3 m),
         level; per leg HAA 0, HFE 0.795399, KFE -1.590798 rad -->
    <key name="stand" qpos="0 0 0.3 1 0 0 0 0 0.795399 -1.590798 0 0.795399 -1.590798 0 0.795399 -1.590798 0 0.795399 -1.590798"/>
  </keyframe>
</mujoco>
