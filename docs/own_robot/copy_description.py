"""Copy the xArm7 description out of example-robot-data into a robots folder of your own.

Usage: python copy_description.py my_robots/my_xarm

Stands in for "your own URDF": afterwards the folder holds xarm_description/urdf/xarm7.urdf, its
meshes and its SRDF, and nothing refers to example-robot-data any more.
"""

import shutil
import sys
from pathlib import Path

import example_robot_data as erd

target = Path(sys.argv[1])
source = Path(erd.getModelPath("xarm_description/urdf")) / "xarm_description"
shutil.copytree(source, target / "xarm_description")
# The meshes are named package://example-robot-data/robots/xarm_description/...:
# name them by the folder that holds the URDF (a ROS package: NAME/urdf, NAME/meshes).
urdf = target / "xarm_description" / "urdf" / "xarm7.urdf"
text = urdf.read_text(encoding="utf-8")
old = "package://example-robot-data/robots/xarm_description/"
urdf.write_text(text.replace(old, "package://xarm_description/"), encoding="utf-8")
print(f"{urdf}: {text.count(old)} mesh paths now name package://xarm_description/")
