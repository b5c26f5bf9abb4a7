<!-- Kirin with light legs (pinnpc): models/kirin/kirin.xml with 1 kg legs (hip 0.5, thigh 0.35,
     shank 0.15 kg; inertias scaled by the same factors) and a 46 kg torso (inertia scaled by
     46/38), so that the robot still weighs 50 kg but its legs are 8 % of it instead of 24 %.
     Geometry, limits, actuators, contacts and names are Kirin's (docs/robot.md, docs/robots.md). -->
<mujoco model="kirin-light">
  <compiler angle="radian" autolimits="true" inertiafromgeom="auto"/>
  <option timestep="0.001" integrator="Euler" cone="elliptic" impratio="100" gravity="0 0 -9.81"/>
  <size nkey="1"/>

  <default>
    <default class="hinge">
      <joint type="hinge" damping="1.0" armature="0.1"/>
    </default>
    <default class="slide">
      <joint type="slide" damping="20" armature="1.0"/>
    </default>
    <default class="visual">
      <geom contype="0" conaffinity="0" group="1" rgba="0.3 0.3 0.35 1"/>
    </default>
    <default class="foot">
      <geom type="sphere" size="0.03" contype="1" conaffinity="0" condim="3"
            friction="1.0 0.005 0.0001" solref="0.005 1" solimp="0.9 0.99 0.001"
            rgba="0.1 0.1 0.1 1"/>
    </default>
  </default>

  <worldbody>
    <light pos="0 0 3" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="50 50 0.1" contype="0" conaffinity="1" condim="3"
          friction="1.0 0.005 0.0001" rgba="0.8 0.8 0.8 1"/>
    <body name="torso" pos="0 0 0.38">
      <freejoint name="root"/>
      <inertial pos="0 0 0" mass="46" diaginertia="0.711463 2.551463 3.066663"/>
      <geom name="torso" type="box" size="0.4 0.2 0.08" contype="1" conaffinity="0"
            rgba="0.6 0.45 0.2 1"/>
      <site name="imu" pos="0 0 0"/>
      <body name="payload" pos="0 0 0">
        <inertial pos="0 0 0" mass="0" diaginertia="0 0 0"/>
      </body>
      <body name="LF_hip" pos="0.30 0.15 0">
        <inertial pos="0 0.04 0" mass="0.5" diaginertia="0.00075 0.00075 0.00075"/>
        <joint name="LF_HAA" class="hinge" axis="1 0 0" range="-0.6 0.6"/>
        <geom class="visual" type="cylinder" size="0.05 0.04" pos="0 0.04 0" euler="1.5707963 0 0"/>
        <body name="LF_thigh" pos="0 0.08 0">
          <inertial pos="0 0 -0.07" mass="0.35" diaginertia="0.00175 0.00175 0.000375"/>
          <joint name="LF_HFE" class="hinge" axis="0 1 0" range="-0.8 1.3"/>
          <geom class="visual" type="capsule" size="0.03" fromto="0 0 0 0 0 -0.2"/>
          <body name="LF_shank" pos="0 0 -0.2" euler="0 -0.6 0">
            <inertial pos="0 0 -0.09" mass="0.15" diaginertia="0.000625 0.000625 0.000075"/>
            <joint name="LF_KFE" class="slide" axis="0 0 -1" range="-0.1 0.1"/>
            <geom class="visual" type="capsule" size="0.02" fromto="0 0 0.05 0 0 -0.136214"/>
            <geom name="LF_foot" class="foot" pos="0 0 -0.166214"/>
          </body>
        </body>
      </body>
      <body name="RF_hip" pos="0.30 -0.15 0">
        <inertial pos="0 -0.04 0" mass="0.5" diaginertia="0.00075 0.00075 0.00075"/>
        <joint name="RF_HAA" class="hinge" axis="1 0 0" range="-0.6 0.6"/>
        <geom class="visual" type="cylinder" size="0.05 0.04" pos="0 -0.04 0" euler="1.5707963 0 0"/>
        <body name="RF_thigh" pos="0 -0.08 0">
          <inertial pos="0 0 -0.07" mass="0.35" diaginertia="0.00175 0.00175 0.000375"/>
          <joint name="RF_HFE" class="hinge" axis="0 1 0" range="-0.8 1.3"/>
          <geom class="visual" type="capsule" size="0.03" fromto="0 0 0 0 0 -0.2"/>
          <body name="RF_shank" pos="0 0 -0.2" euler="0 -0.6 0">
            <inertial pos="0 0 -0.09" mass="0.15" diaginertia="0.000625 0.000625 0.000075"/>
            <joint name="RF_KFE" class="slide" axis="0 0 -1" range="-0.1 0.1"/>
            <geom class="visual" type="capsule" size="0.02" fromto="0 0 0.05 0 0 -0.136214"/>
            <geom name="RF_foot" class="foot" pos="0 0 -0.166214"/>
          </body>
        </body>
      </body>
      <body name="LH_hip" pos="-0.30 0.15 0">
        <inertial pos="0 0.04 0" mass="0.5" diaginertia="0.00075 0.00075 0.00075"/>
        <joint name="LH_HAA" class="hinge" axis="1 0 0" range="-0.6 0.6"/>
        <geom class="visual" type="cylinder" size="0.05 0.04" pos="0 0.04 0" euler="1.5707963 0 0"/>
        <body name="LH_thigh" pos="0 0.08 0">
          <inertial pos="0 0 -0.07" mass="0.35" diaginertia="0.00175 0.00175 0.000375"/>
          <joint name="LH_HFE" class="hinge" axis="0 1 0" range="-0.8 1.3"/>
          <geom class="visual" type="capsule" size="0.03" fromto="0 0 0 0 0 -0.2"/>
          <body name="LH_shank" pos="0 0 -0.2" euler="0 -0.6 0">
            <inertial pos="0 0 -0.09" mass="0.15" diaginertia="0.000625 0.000625 0.000075"/>
            <joint name="LH_KFE" class="slide" axis="0 0 -1" range="-0.1 0.1"/>
            <geom class="visual" type="capsule" size="0.02" fromto="0 0 0.05 0 0 -0.136214"/>
            <geom name="LH_foot" class="foot" pos="0 0 -0.166214"/>
          </body>
        </body>
      </body>
      <body name="RH_hip" pos="-0.30 -0.15 0">
        <inertial pos="0 -0.04 0" mass="0.5" diaginertia="0.00075 0.00075 0.00075"/>
        <joint name="RH_HAA" class="hinge" axis="1 0 0" range="-0.6 0.6"/>
        <geom class="visual" type="cylinder" size="0.05 0.04" pos="0 -0.04 0" euler="1.5707963 0 0"/>
        <body name="RH_thigh" pos="0 -0.08 0">
          <inertial pos="0 0 -0.07" mass="0.35" diaginertia="0.00175 0.00175 0.000375"/>
          <joint name="RH_HFE" class="hinge" axis="0 1 0" range="-0.8 1.3"/>
          <geom class="visual" type="capsule" size="0.03" fromto="0 0 0 0 0 -0.2"/>
          <body name="RH_shank" pos="0 0 -0.2" euler="0 -0.6 0">
            <inertial pos="0 0 -0.09" mass="0.15" diaginertia="0.000625 0.000625 0.000075"/>
            <joint name="RH_KFE" class="slide" axis="0 0 -1" range="-0.1 0.1"/>
            <geom class="visual" type="capsule" size="0.02" fromto="0 0 0.05 0 0 -0.136214"/>
            <geom name="RH_foot" class="foot" pos="0 0 -0.166214"/>
          </body>
        </body>
      </body>

    </body>
  </worldbody>

  <actuator>
    <motor name="LF_HAA" joint="LF_HAA" gear="1" ctrlrange="-350 350"/>
    <motor name="LF_HFE" joint="LF_HFE" gear="1" ctrlrange="-350 350"/>
    <motor name="LF_KFE" joint="LF_KFE" gear="1" ctrlrange="-3500 3500"/>
    <motor name="RF_HAA" joint="RF_HAA" gear="1" ctrlrange="-350 350"/>
    <motor name="RF_HFE" joint="RF_HFE" gear="1" ctrlrange="-350 350"/>
    <motor name="RF_KFE" joint="RF_KFE" gear="1" ctrlrange="-3500 3500"/>
    <motor name="LH_HAA" joint="LH_HAA" gear="1" ctrlrange="-350 350"/>
    <motor name="LH_HFE" joint="LH_HFE" gear="1" ctrlrange="-350 350"/>
    <motor name="LH_KFE" joint="LH_KFE" gear="1" ctrlrange="-3500 3500"/>
    <motor name="RH_HAA" joint="RH_HAA" gear="1" ctrlrange="-350 350"/>
    <motor name="RH_HFE" joint="RH_HFE" gear="1" ctrlrange="-350 350"/>
    <motor name="RH_KFE" joint="RH_KFE" gear="1" ctrlrange="-3500 3500"/>
  </actuator>

  <sensor>
    <framequat name="imu_quat" objtype="site" objname="imu"/>
    <gyro name="imu_gyro" site="imu"/>
    <accelerometer name="imu_acc" site="imu"/>
    <jointpos name="LF_HAA_q" joint="LF_HAA"/>
    <jointpos name="LF_HFE_q" joint="LF_HFE"/>
    <jointpos name="LF_KFE_q" joint="LF_KFE"/>
    <jointpos name="RF_HAA_q" joint="RF_HAA"/>
    <jointpos name="RF_HFE_q" joint="RF_HFE"/>
    <jointpos name="RF_KFE_q" joint="RF_KFE"/>
    <jointpos name="LH_HAA_q" joint="LH_HAA"/>
    <jointpos name="LH_HFE_q" joint="LH_HFE"/>
    <jointpos name="LH_KFE_q" joint="LH_KFE"/>
    <jointpos name="RH_HAA_q" joint="RH_HAA"/>
    <jointpos name="RH_HFE_q" joint="RH_HFE"/>
    <jointpos name="RH_KFE_q" joint="RH_KFE"/>
    <jointvel name="LF_HAA_qd" joint="LF_HAA"/>
    <jointvel name="LF_HFE_qd" joint="LF_HFE"/>
    <jointvel name="LF_KFE_qd" joint="LF_KFE"/>
    <jointvel name="RF_HAA_qd" joint="RF_HAA"/>
    <jointvel name="RF_HFE_qd" joint="RF_HFE"/>
    <jointvel name="RF_KFE_qd" joint="RF_KFE"/>
    <jointvel name="LH_HAA_qd" joint="LH_HAA"/>
    <jointvel name="LH_HFE_qd" joint="LH_HFE"/>
    <jointvel name="LH_KFE_qd" joint="LH_KFE"/>
    <jointvel name="RH_HAA_qd" joint="RH_HAA"/>
    <jointvel name="RH_HFE_qd" joint="RH_HFE"/>
    <jointvel name="RH_KFE_qd" joint="RH_KFE"/>
    <actuatorfrc name="LF_HAA_tau" actuator="LF_HAA"/>
    <actuatorfrc name="LF_HFE_tau" actuator="LF_HFE"/>
    <actuatorfrc name="LF_KFE_tau" actuator="LF_KFE"/>
    <actuatorfrc name="RF_HAA_tau" actuator="RF_HAA"/>
    <actuatorfrc name="RF_HFE_tau" actuator="RF_HFE"/>
    <actuatorfrc name="RF_KFE_tau" actuator="RF_KFE"/>
    <actuatorfrc name="LH_HAA_tau" actuator="LH_HAA"/>
    <actuatorfrc name="LH_HFE_tau" actuator="LH_HFE"/>
    <actuatorfrc name="LH_KFE_tau" actuator="LH_KFE"/>
    <actuatorfrc name="RH_HAA_tau" actuator="RH_HAA"/>
    <actuatorfrc name="RH_HFE_tau" actuator="RH_HFE"/>
    <actuatorfrc name="RH_KFE_tau" actuator="RH_KFE"/>
  </sensor>

  <keyframe>
    <!-- standing: base 0.38 m, level; per leg HAA 0, HFE 0.271469 rad, KFE 0 (mid-travel) -->
    <key name="stand" qpos="0 0 0.38 1 0 0 0 0 0.271469 0 0 0.271469 0 0 0.271469 0 0 0.271469 0"/>
  </keyframe>
</mujoco>
