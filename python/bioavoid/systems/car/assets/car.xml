<mujoco model="car">
  <compiler angle="radian"/>

  <asset>
    <material name="car_mat" rgba="0.15 0.35 0.8 1"/>
    <material name="tyre_mat" rgba="0.08 0.08 0.08 1"/>
  </asset>

  <worldbody>
    <geom name="floor" size="10 10 1" type="plane" conaffinity="2"/>
    <light name="sun" pos="0 0 20" dir="0.282216 0.188144 -0.940721" type="directional"/>
    <body name="car">
      <joint name="car_x" type="slide" axis="1 0 0"/>
      <joint name="car_y" type="slide" axis="0 1 0"/>
      <joint name="car_yaw"/>
      <geom name="chassis" size="2 0.9 0.6" pos="1 0 0.9" type="box" contype="2" mass="1200" material="car_mat"/>
      <site name="lidar0" size="0.05" pos="0 0 1.7" quat="0.707107 0 0.707107 0" group="5"/>
      <site name="lidar1" size="0.05" pos="0 0 1.7" quat="0.695067 -0.129931 0.695067 0.129931" group="5"/>
      <site name="lidar2" size="0.05" pos="0 0 1.7" quat="0.659357 -0.255436 0.659357 0.255436" group="5"/>
      <site name="lidar3" size="0.05" pos="0 0 1.7" quat="0.601194 -0.372244 0.601194 0.372244" group="5"/>
      <site name="lidar4" size="0.05" pos="0 0 1.7" quat="0.522558 -0.476375 0.522558 0.476375" group="5"/>
      <site name="lidar5" size="0.05" pos="0 0 1.7" quat="0.426127 -0.564283 0.426127 0.564283" group="5"/>
      <site name="lidar6" size="0.05" pos="0 0 1.7" quat="0.315185 -0.632976 0.315185 0.632976" group="5"/>
      <site name="lidar7" size="0.05" pos="0 0 1.7" quat="0.193509 -0.680113 0.193509 0.680113" group="5"/>
      <site name="lidar8" size="0.05" pos="0 0 1.7" quat="0.0652436 -0.70409 0.0652436 0.70409" group="5"/>
      <site name="lidar9" size="0.05" pos="0 0 1.7" quat="-0.0652436 -0.70409 -0.0652436 0.70409" group="5"/>
      <site name="lidar10" size="0.05" pos="0 0 1.7" quat="-0.193509 -0.680113 -0.193509 0.680113" group="5"/>
      <site name="lidar11" size="0.05" pos="0 0 1.7" quat="-0.315185 -0.632976 -0.315185 0.632976" group="5"/>
      <site name="lidar12" size="0.05" pos="0 0 1.7" quat="-0.426127 -0.564283 -0.426127 0.564283" group="5"/>
      <site name="lidar13" size="0.05" pos="0 0 1.7" quat="-0.522558 -0.476375 -0.522558 0.476375" group="5"/>
      <site name="lidar14" size="0.05" pos="0 0 1.7" quat="-0.601194 -0.372244 -0.601194 0.372244" group="5"/>
      <site name="lidar15" size="0.05" pos="0 0 1.7" quat="-0.659357 -0.255436 -0.659357 0.255436" group="5"/>
      <site name="lidar16" size="0.05" pos="0 0 1.7" quat="-0.695067 -0.129931 -0.695067 0.129931" group="5"/>
      <site name="lidar17" size="0.05" pos="0 0 1.7" quat="-0.707107 0 -0.707107 0" group="5"/>
      <camera name="chase" quat="0.601501 0.371748 -0.371748 -0.601501" pos="-12 0 7" fovy="50"/>
      <body name="wheel_fl" pos="2 0.8 0.35">
        <joint name="steer_fl"/>
        <joint name="spin_fl" axis="0 1 0"/>
        <geom name="tyre_fl" size="0.35 0.12" quat="0.707107 0.707107 0 0" type="cylinder" contype="0" conaffinity="0" mass="15" material="tyre_mat"/>
      </body>
      <body name="wheel_fr" pos="2 -0.8 0.35">
        <joint name="steer_fr"/>
        <joint name="spin_fr" axis="0 1 0"/>
        <geom name="tyre_fr" size="0.35 0.12" quat="0.707107 0.707107 0 0" type="cylinder" contype="0" conaffinity="0" mass="15" material="tyre_mat"/>
      </body>
      <body name="wheel_rl" pos="0 0.8 0.35">
        <joint name="spin_rl" axis="0 1 0"/>
        <geom name="tyre_rl" size="0.35 0.12" quat="0.707107 0.707107 0 0" type="cylinder" contype="0" conaffinity="0" mass="15" material="tyre_mat"/>
      </body>
      <body name="wheel_rr" pos="0 -0.8 0.35">
        <joint name="spin_rr" axis="0 1 0"/>
        <geom name="tyre_rr" size="0.35 0.12" quat="0.707107 0.707107 0 0" type="cylinder" contype="0" conaffinity="0" mass="15" material="tyre_mat"/>
      </body>
    </body>
  </worldbody>

  <sensor>
    <rangefinder site="lidar0" name="lidar0"/>
    <rangefinder site="lidar1" name="lidar1"/>
    <rangefinder site="lidar2" name="lidar2"/>
    <rangefinder site="lidar3" name="lidar3"/>
    <rangefinder site="lidar4" name="lidar4"/>
    <rangefinder site="lidar5" name="lidar5"/>
    <rangefinder site="lidar6" name="lidar6"/>
    <rangefinder site="lidar7" name="lidar7"/>
    <rangefinder site="lidar8" name="lidar8"/>
    <rangefinder site="lidar9" name="lidar9"/>
    <rangefinder site="lidar10" name="lidar10"/>
    <rangefinder site="lidar11" name="lidar11"/>
    <rangefinder site="lidar12" name="lidar12"/>
    <rangefinder site="lidar13" name="lidar13"/>
    <rangefinder site="lidar14" name="lidar14"/>
    <rangefinder site="lidar15" name="lidar15"/>
    <rangefinder site="lidar16" name="lidar16"/>
    <rangefinder site="lidar17" name="lidar17"/>
  </sensor>
</mujoco>
