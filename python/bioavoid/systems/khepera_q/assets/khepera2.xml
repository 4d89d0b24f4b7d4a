<mujoco model="bioavoid_khepera2">
  <compiler angle="radian"/>

  <option timestep="0.0025" integrator="implicitfast"/>

  <statistic extent="2" center="0 0 0.1"/>

  <visual>
    <quality shadowsize="0" offsamples="0" numquads="1"/>
    <map znear="0.00125"/>
  </visual>

  <default>
    <default class="khepera">
      <geom contype="2" group="1" friction="0.6" rgba="0.1 0.45 0.15 1"/>
      <default class="wheel">
        <joint armature="5e-06" axis="0 1 0"/>
        <geom size="0.0075 0.001 0" type="cylinder" priority="1" friction="1" solref="0.005" solimp="0.95 0.99" rgba="0.75 0.76 0.78 1" mass="0.003"/>
        <general forcerange="-0.01 0.01" input="vel" biastype="affine" gainprm="0.002" biasprm="0 0 -0.002"/>
      </default>
      <default class="slider">
        <geom size="0.003 0 0" condim="1" priority="1" rgba="0.9 0.9 0.9 1" mass="0.0005"/>
      </default>
      <default class="turret">
        <geom contype="0" conaffinity="0" rgba="0.2 0.2 0.22 1"/>
      </default>
    </default>
  </default>

  <worldbody>
    <body name="khepera" childclass="khepera">
      <joint name="root" type="free"/>
      <geom name="body" size="0.035 0.0135" pos="0 0 0.0165" type="cylinder" mass="0.065"/>
      <geom name="slider_front" class="slider" pos="0.02 0 0.003"/>
      <geom name="slider_rear" class="slider" pos="-0.02 0 0.003"/>
      <geom name="turret" class="turret" size="0.01 0.012 0.0075" pos="0.012 0 0.0375" type="box" mass="0.008"/>
      <site name="heading" size="0.002" pos="0.035 0 0.03" group="5"/>
      <site name="ds0" size="0.001" pos="0.0129239 0.0319878 0.015" quat="0 0 0.707107 0.707107" group="5"/>
      <site name="ds1" size="0.001" pos="0.0252317 0.0235289 0.015" quat="0.270598 0.270598 0.653281 0.653281" group="5"/>
      <site name="ds2" size="0.001" pos="0.0336158 0.00776081 0.015" quat="0.454519 0.454519 0.541675 0.541675" group="5"/>
      <site name="ds3" size="0.001" pos="0.0336158 -0.00776081 0.015" quat="0.541675 0.541675 0.454519 0.454519" group="5"/>
      <site name="ds4" size="0.001" pos="0.0252317 -0.0235289 0.015" quat="0.653281 0.653281 0.270598 0.270598" group="5"/>
      <site name="ds5" size="0.001" pos="0.0129239 -0.0319878 0.015" quat="0.707107 0.707107 0 0" group="5"/>
      <site name="ds6" size="0.001" pos="-0.0319878 -0.0129239 0.015" quat="-0.5 -0.5 0.5 0.5" group="5"/>
      <site name="ds7" size="0.001" pos="-0.0319878 0.0129239 0.015" quat="-0.5 -0.5 0.5 0.5" group="5"/>
      <camera name="k213" quat="0.5 0.5 -0.5 -0.5" pos="0.022 0 0.045" fovy="2.32667"/>
      <body name="left_wheel" pos="0 0.0265 0.0075">
        <joint name="left_wheel" class="wheel"/>
        <geom name="left_wheel" class="wheel" quat="0.707107 -0.707107 0 0"/>
      </body>
      <body name="right_wheel" pos="0 -0.0265 0.0075">
        <joint name="right_wheel" class="wheel"/>
        <geom name="right_wheel" class="wheel" quat="0.707107 -0.707107 0 0"/>
      </body>
    </body>
  </worldbody>

  <actuator>
    <general name="left_wheel" class="wheel" joint="left_wheel"/>
    <general name="right_wheel" class="wheel" joint="right_wheel"/>
  </actuator>

  <sensor>
    <rangefinder site="ds0" name="ds0"/>
    <rangefinder site="ds1" name="ds1"/>
    <rangefinder site="ds2" name="ds2"/>
    <rangefinder site="ds3" name="ds3"/>
    <rangefinder site="ds4" name="ds4"/>
    <rangefinder site="ds5" name="ds5"/>
    <rangefinder site="ds6" name="ds6"/>
    <rangefinder site="ds7" name="ds7"/>
  </sensor>
</mujoco>
