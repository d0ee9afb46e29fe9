<!-- Whiteboard scene, in the whiteboard task frame: x right, y up on the board, z out of the board
     towards the robot, origin at the lower-left corner of the working area (0.6 m x 0.45 m).
     The board surface is the plane z = 0. The soft contact (solimp width 5 mm) gives the few
     millimetres of compliance that let the eraser follow a path on the board surface. -->
<mujoco model="whiteboard">
  <worldbody>
    <body name="whiteboard">
      <geom name="board" type="box" size="0.36 0.28 0.01" pos="0.3 0.225 -0.01" rgba="0.96 0.96 0.96 1"
            friction="0.3 0.005 0.0001" solref="0.01 1" solimp="0.9 0.95 0.005 0.5 2"/>
      <geom name="board_rim" type="box" size="0.37 0.29 0.008" pos="0.3 0.225 -0.025" rgba="0.6 0.6 0.65 1"
            contype="0" conaffinity="0"/>
      <geom name="working_area" type="box" size="0.3 0.225 0.0001" pos="0.3 0.225 0.0008"
            rgba="0.85 0.9 1 0.5" contype="0" conaffinity="0"/>
      <site name="whiteboard_origin" pos="0 0 0" size="0.01" rgba="1 0 0 1"/>
    </body>
  </worldbody>
</mujoco>
