<!-- Table scene, in the table task frame: z up from the table top (the plane z = 0), origin at the
     centre of the 0.6 m x 0.6 m top. Four 5 cm cubes box_0 ... box_3 rest on it (free bodies);
     their start positions can be changed with the API (toolbox.robot.Scene.place_box). -->
<mujoco model="table">
  <worldbody>
    <body name="table">
      <geom name="table_top" type="box" size="0.3 0.3 0.02" pos="0 0 -0.02" rgba="0.55 0.4 0.3 1"
            friction="0.8 0.005 0.0001"/>
      <site name="table_origin" pos="0 0 0" size="0.01" rgba="1 0 0 1"/>
    </body>
    <body name="box_0" pos="-0.15 -0.15 0.025">
      <freejoint name="box_0"/>
      <geom name="box_0" type="box" size="0.025 0.025 0.025" mass="0.1" rgba="0.85 0.2 0.2 1"/>
    </body>
    <body name="box_1" pos="0.15 -0.15 0.025">
      <freejoint name="box_1"/>
      <geom name="box_1" type="box" size="0.025 0.025 0.025" mass="0.1" rgba="0.2 0.7 0.2 1"/>
    </body>
    <body name="box_2" pos="-0.15 0.15 0.025">
      <freejoint name="box_2"/>
      <geom name="box_2" type="box" size="0.025 0.025 0.025" mass="0.1" rgba="0.2 0.3 0.85 1"/>
    </body>
    <body name="box_3" pos="0.15 0.15 0.025">
      <freejoint name="box_3"/>
      <geom name="box_3" type="box" size="0.025 0.025 0.025" mass="0.1" rgba="0.9 0.8 0.1 1"/>
    </body>
  </worldbody>
</mujoco>
