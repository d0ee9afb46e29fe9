"""The MuJoCo model of a robot in a scene: Pinocchio's URDF, the tool, the scene, actuators.

The URDF's mesh paths are made absolute (``package://`` names resolved, see
:func:`toolbox.robot.urdf.mesh_path`) and its collision meshes are used (MuJoCo cannot read the
visual ``.dae`` files). Link pairs that the robot's SRDF marks ``disable_collisions`` are
excluded, as in Pinocchio's collision checking. Every driven joint gets a position actuator with
gains ``kp``, ``kv``; the robot's links are gravity compensated, like a real arm's controller.
The scene file is placed at its task frame.
"""

from __future__ import annotations

import fnmatch

import mujoco
import numpy as np
from numpy.typing import ArrayLike, NDArray

from .exceptions import SceneError, UnknownNameError
from .model import Robot
from .transforms import mujoco_quat
from .urdf import disabled_pairs, urdf_for_mujoco

__all__ = ["Scene"]

TOOL_GEOM = "tool"
TCP_SITE = "tcp"
TOOL_BODY = "tool_body"
TOOL_JOINT = "tool_compliance"
TOOL_FACE_SITE = "tool_face"


class Scene:
    """A robot (with its tool) in an optional scene, compiled for MuJoCo.

    Args:
        robot: the robot; its mounted tool is added to the tool frame's body as the geom ``"tool"``,
            its TCP as the site ``"tcp"``.
        scene: a scene of the robot's configuration (``"whiteboard"``, ``"table"``) or ``None``.
        timestep: simulation step [s].
        kp: position gain of the joint actuators [N m / rad].
        kv: velocity gain of the joint actuators [N m s / rad].
        armature: rotor inertia added to each driven joint [kg m^2].

    Attributes:
        model, data: the MuJoCo model and data.
        robot: the robot.
        qpos_index, dof_index: addresses of the driven joints in ``qpos`` / ``qvel`` (nq,).
        actuator_index: actuator of each driven joint (nq,).
        robot_geoms: geom ids of the robot's links and tool.
        box_names: free bodies of the scene (``box_0`` ...), without the scene prefix.
    """

    def __init__(
        self,
        robot: Robot,
        scene: str | None = None,
        *,
        timestep: float = 1e-3,
        kp: float = 50000.0,
        kv: float = 2000.0,
        armature: float = 0.2,
    ) -> None:
        self.robot = robot
        self.kp, self.kv = float(kp), float(kv)
        self.scene = None if scene is None else robot.config.scene(scene)
        self.prefix = "" if self.scene is None else f"{self.scene.name}/"
        urdf_text = urdf_for_mujoco(robot.urdf)  # RobotConfigError names a mesh it cannot find
        try:
            spec = mujoco.MjSpec.from_string(urdf_text)
        except ValueError as exc:
            raise SceneError(f"MuJoCo cannot load {robot.urdf}: {exc}") from None
        spec.compiler.discardvisual = False  # keep the scene's decor (the URDF's visuals are gone)
        spec.option.timestep = float(timestep)
        spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
        robot_bodies = [b.name for b in spec.bodies if b.name != "world"]
        for body in spec.bodies:
            if body.name != "world":
                body.gravcomp = 1.0
        for a, b in disabled_pairs(robot.config.model, robot.config.srdf):
            if a in robot_bodies and b in robot_bodies:
                spec.add_exclude(bodyname1=a, bodyname2=b)
        self._add_tool(spec)
        for name in (*robot.joint_names, *robot.config.locked_joints):
            joint = spec.joint(name)
            joint.armature = armature
            act = spec.add_actuator(name=name, target=name, trntype=mujoco.mjtTrn.mjTRN_JOINT)
            act.set_to_position(kp=self.kp, kv=self.kv)
        self._add_decor(spec)
        if self.scene is not None:
            self._add_scene(spec)
        try:
            self.model = spec.compile()
        except ValueError as exc:
            raise SceneError(f"MuJoCo cannot compile the scene: {exc}") from None
        self.spec = spec
        self.data = mujoco.MjData(self.model)
        m = self.model
        jids = [m.joint(n).id for n in robot.joint_names]
        self.qpos_index = np.array([m.jnt_qposadr[j] for j in jids])
        self.dof_index = np.array([m.jnt_dofadr[j] for j in jids])
        self.actuator_index = np.array([m.actuator(n).id for n in robot.joint_names])
        self.locked_actuators = {m.actuator(n).id: v for n, v in robot.config.locked_joints.items()}
        body_ids = {m.body(n).id for n in robot_bodies}
        if robot.tool is not None:
            body_ids.add(m.body(TOOL_BODY).id)
        self.robot_geoms = np.array([g for g in range(m.ngeom) if m.geom_bodyid[g] in body_ids])
        self.tool_geom = m.geom(TOOL_GEOM).id if robot.tool is not None else -1
        self.tcp_site = m.site(TCP_SITE).id
        self.tool_face_site = m.site(TOOL_FACE_SITE).id if robot.tool is not None else self.tcp_site
        self.box_names = tuple(
            m.body(b).name[len(self.prefix) :]
            for b in range(m.nbody)
            if m.body_jntnum[b] == 1 and m.jnt_type[m.body_jntadr[b]] == mujoco.mjtJoint.mjJNT_FREE
        )
        self._box_start: dict[str, NDArray[np.float64]] = {}
        self.reset()

    # --- building ---------------------------------------------------------------------------
    def _add_tool(self, spec: mujoco.MjSpec) -> None:
        body = spec.body(self.robot.config.tool_frame)
        tool = self.robot.tool
        body.add_site(
            name=TCP_SITE, pos=list(tool.tcp_xyz) if tool else [0, 0, 0], size=[0.005, 0, 0]
        )
        if tool is None:
            return
        sx, sy, sz = tool.size
        holder = body.add_body(name=TOOL_BODY, gravcomp=1.0)
        holder.explicitinertial = True
        holder.mass = tool.mass
        holder.ipos = [0, 0, sz / 2]
        holder.inertia = [
            tool.mass * (sy**2 + sz**2) / 12,
            tool.mass * (sx**2 + sz**2) / 12,
            tool.mass * (sx**2 + sy**2) / 12,
        ]
        if tool.stiffness is not None:  # a compliant tool: a spring along the tool axis
            holder.add_joint(
                name=TOOL_JOINT,
                type=mujoco.mjtJoint.mjJNT_SLIDE,
                axis=[0, 0, 1],
                stiffness=tool.stiffness,
                damping=2.0 * np.sqrt(tool.stiffness * tool.mass),
                range=[-tool.travel, tool.travel],
                limited=mujoco.mjtLimited.mjLIMITED_TRUE,
            )
        holder.add_geom(
            name=TOOL_GEOM,
            type=mujoco.mjtGeom.mjGEOM_BOX,
            size=[sx / 2, sy / 2, sz / 2],
            pos=[0, 0, sz / 2],
            rgba=list(tool.rgba),
            friction=[0.3, 0.005, 0.0001],
        )
        holder.add_site(name=TOOL_FACE_SITE, pos=list(tool.tcp_xyz), size=[0.004, 0, 0])
        near = {body.name}
        if body.parent is not None:
            near.add(body.parent.name)
        for other in spec.bodies:  # the tool may overlap the hand and its fingers: not a collision
            if other.name in near or (other.parent is not None and other.parent.name in near):
                if other.name not in ("world", TOOL_BODY):
                    spec.add_exclude(bodyname1=TOOL_BODY, bodyname2=other.name)

    def _add_decor(self, spec: mujoco.MjSpec) -> None:
        spec.worldbody.add_light(pos=[0.3, 0.0, 2.0], dir=[0, 0, -1], diffuse=[0.8, 0.8, 0.8])
        spec.worldbody.add_light(pos=[-1.0, 0.5, 1.5], dir=[1, -0.3, -0.8], diffuse=[0.5, 0.5, 0.5])
        spec.worldbody.add_geom(
            name="floor",
            type=mujoco.mjtGeom.mjGEOM_BOX,
            size=[1.5, 1.5, 0.005],
            pos=[0.3, 0, -0.007],
            rgba=[0.85, 0.85, 0.8, 1],
            contype=0,
            conaffinity=0,
        )

    def _add_scene(self, spec: mujoco.MjSpec) -> None:
        assert self.scene is not None  # internal invariant, not user input
        try:
            child = mujoco.MjSpec.from_file(str(self.scene.file))
        except ValueError as exc:
            raise SceneError(
                f"MuJoCo cannot load the scene file {self.scene.file}: {exc}"
            ) from None
        placement = self.robot.task_frame(self.scene.task_frame)
        frame = spec.worldbody.add_frame(
            pos=list(placement.translation), quat=list(mujoco_quat(placement.rotation))
        )
        spec.attach(child, prefix=self.prefix, frame=frame)
        tool_body = self.robot.config.tool_frame
        for box in [b.name for b in spec.bodies if b.name.startswith(f"{self.prefix}box_")]:
            weld = spec.add_equality(name=f"grasp_{box[len(self.prefix) :]}")
            weld.type = mujoco.mjtEq.mjEQ_WELD
            weld.objtype = mujoco.mjtObj.mjOBJ_BODY
            weld.name1, weld.name2 = tool_body, box
            weld.active = False

    # --- state ------------------------------------------------------------------------------
    def joint_setup(self) -> dict[str, str | None]:
        """What a joint trajectory run in this scene records beside it.

        Returns:
            ``{"robot", "tool_frame", "task_frame", "scene"}`` (the last two ``None`` without a
            scene), the ``setup`` of :func:`~toolbox.robot.export.write_joint_csv` and
            :func:`~toolbox.robot.export.write_joint_json`, which ``dmp-toolbox check`` reads.
        """
        return {
            "robot": self.robot.config.name,
            "tool_frame": self.robot.tcp_frame,
            "task_frame": None if self.scene is None else self.scene.task_frame,
            "scene": None if self.scene is None else self.scene.name,
        }

    def reset(self, q: ArrayLike | None = None) -> None:
        """Reset the simulation, the driven joints at ``q`` (nq,) [rad] (default home), at rest.

        Boxes placed with :meth:`place_box` start where they were placed, the others where the
        scene file puts them.
        """
        mujoco.mj_resetData(self.model, self.data)
        q = self.robot.home if q is None else np.asarray(q, dtype=float)
        self.data.qpos[self.qpos_index] = q
        self.data.ctrl[self.actuator_index] = q
        jnt_qpos = {
            n: self.model.jnt_qposadr[self.model.joint(n).id]
            for n in self.robot.config.locked_joints
        }
        for act, value in self.locked_actuators.items():
            self.data.ctrl[act] = value
            self.data.qpos[jnt_qpos[self.model.actuator(act).name]] = value
        for box, world in self._box_start.items():
            self._put_box(box, world)
        mujoco.mj_forward(self.model, self.data)
        self._seat_tool()

    def _seat_tool(self) -> None:
        """Start a compliant tool that begins inside the task surface compressed onto it."""
        tool = self.robot.tool
        if tool is None or tool.stiffness is None or self.scene is None:
            return
        frame = self.robot.task_frame(self.scene.task_frame)
        height = float(
            (self.data.site_xpos[self.tool_face_site] - frame.translation) @ frame.rotation[:, 2]
        )
        if height < 0.0:
            adr = self.model.jnt_qposadr[self.model.joint(TOOL_JOINT).id]
            self.data.qpos[adr] = max(
                height, -tool.travel
            )  # the slide axis points into the surface
            mujoco.mj_forward(self.model, self.data)

    def _box(self, box: str) -> int:
        if box not in self.box_names:
            raise UnknownNameError(
                f"unknown box {box!r}; valid: {', '.join(self.box_names) or 'none'}"
            )
        return int(self.model.body(self.prefix + box).id)

    def place_box(self, box: str, xyz: ArrayLike) -> None:
        """Put a box's centre at ``xyz`` (3,) in the scene's task frame [m], at rest, upright.

        The placement is kept: every :meth:`reset` (and so every check) starts from it.
        """
        self._box(box)
        p = np.asarray(xyz, dtype=float).reshape(3)
        if not np.all(np.isfinite(p)):
            raise SceneError(f"box position must be 3 finite numbers [m], got {xyz!r}")
        frame = self.robot.task_frame(self.scene.task_frame) if self.scene else None
        world = p if frame is None else frame.rotation @ p + frame.translation
        self._box_start[box] = world
        self._put_box(box, world)
        mujoco.mj_forward(self.model, self.data)

    def _put_box(self, box: str, world: NDArray[np.float64]) -> None:
        bid = self._box(box)
        jnt = self.model.body_jntadr[bid]
        adr, dof = self.model.jnt_qposadr[jnt], self.model.jnt_dofadr[jnt]
        self.data.qpos[adr : adr + 3] = world
        self.data.qpos[adr + 3 : adr + 7] = [1, 0, 0, 0]
        self.data.qvel[dof : dof + 6] = 0

    def box_position(self, box: str) -> NDArray[np.float64]:
        """A box's centre in the scene's task frame (3,) [m]."""
        world = self.data.xpos[self._box(box)]
        if self.scene is None:
            return world.copy()
        frame = self.robot.task_frame(self.scene.task_frame)
        return frame.rotation.T @ (world - frame.translation)

    def set_grasp(self, box: str, attached: bool) -> None:
        """Weld ``box`` to the tool at their current relative pose (grasp), or release it."""
        bid = self._box(box)
        eq = self.model.equality(f"grasp_{box}").id
        if attached:
            tool = self.model.body(self.robot.config.tool_frame).id
            d = self.data
            r1, r2 = d.xmat[tool].reshape(3, 3), d.xmat[bid].reshape(3, 3)
            rel_pos = r1.T @ (d.xpos[bid] - d.xpos[tool])
            self.model.eq_data[eq, 0:3] = 0.0  # anchor: the box's origin, in the box frame
            self.model.eq_data[eq, 3:6] = rel_pos
            self.model.eq_data[eq, 6:10] = mujoco_quat(r1.T @ r2)
            self.model.eq_data[eq, 10] = 1.0
        self.data.eq_active[eq] = 1 if attached else 0

    def allowed_pairs(self) -> NDArray[np.bool_]:
        """(ngeom, ngeom) matrix: True where a contact is a collision to report.

        A contact is a collision when it involves the robot (links or tool) and its pair is not one
        of the scene's ``allowed_contacts``.
        """
        m = self.model
        names = [
            m.geom(g).name[len(self.prefix) :]
            if m.geom(g).name.startswith(self.prefix)
            else m.geom(g).name
            for g in range(m.ngeom)
        ]
        names = [TOOL_GEOM if g == self.tool_geom else n for g, n in enumerate(names)]
        robot = np.zeros(m.ngeom, dtype=bool)
        robot[self.robot_geoms] = True
        bad = robot[:, None] | robot[None, :]
        pairs = self.scene.allowed_contacts if self.scene else ()
        for a, b in pairs:
            ia = np.array([fnmatch.fnmatchcase(n, a) for n in names])
            ib = np.array([fnmatch.fnmatchcase(n, b) for n in names])
            ok = ia[:, None] & ib[None, :]
            bad &= ~(ok | ok.T)
        return bad
