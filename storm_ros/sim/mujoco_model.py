"""
Build the MuJoCo model of the cell: urdf/panda.urdf, torque motors and the scene.

Physics runs at 1 ms with MuJoCo's semi-implicit Euler integrator. Each arm
joint gets a motor (gear 1, control = joint torque in Nm, limited to the URDF
effort) and a rotor inertia (armature) from the simulator settings.

Self-contacts excluded here (MuJoCo already skips parent-child pairs of moving
bodies and the bodies fixed to one another, but not pairs with the static
link0): the primitive geometry of urdf/panda.urdf was checked at the ready
pose and at 5000 uniform in-limit configurations. Two pairs overlap by
construction and are excluded:

- panda_link0 / panda_link1: the base block and the link-1 column overlap in
  every configuration (Menagerie excludes the same pair);
- panda_link5 / panda_link7: the link-7 side bump and the link-5 wrist housing
  meet through the short link-6 housing in 27 % of configurations, at any
  joint-6 angle (depth up to 18 mm), a fit artefact of two neighbouring housings.

Every other pair that touches (e.g. link5 / hand, 8 %, only for joint 6 below
0.75 rad: the hand folded onto the forearm) is a real self-collision and is kept.

A moving obstacle is a mocap body of its own name at the origin, its geom at
the obstacle's resting pose in MOVING_GEOM_GROUP; the simulator moves the body
(Simulator.step). It pushes the arm as an infinitely heavy body would.

A scene with a tray and a ball (balancing task) adds a ``tray`` body fixed to
panda_hand_tcp at the tray frame (its box below the frame's z = 0 surface) and
a free ``ball`` body after the arm, so the arm's joints stay the first n of
qpos and qvel; the ball is a hollow shell (inertia 2/3 m r^2, a table-tennis
ball: rolling, it accelerates at 3/5 of the frictionless model's rate). Both
geoms go to TASK_GEOM_GROUP, which the depth camera does not see. Contact
bits: the tray touches only the ball; the ball touches the tray, the robot and
the table (it lands there when it falls off).
"""

import mujoco
import numpy as np
from storm_ros.robot.model import RobotModel
from storm_ros.robot.transforms import quat_xyzw_to_wxyz
from storm_ros.world.scene import Primitive, Scene

PHYSICS_TIMESTEP = 0.001
ROBOT_GEOM_GROUP, SCENE_GEOM_GROUP, TASK_GEOM_GROUP, MOVING_GEOM_GROUP = 0, 2, 3, 4
"""MuJoCo geom groups: the URDF's collision geoms stay in group 0, static scene objects go
to 2, the tray and the ball to 3, moving obstacles to 4."""
TRAY_BODY, BALL_BODY = 'tray', 'ball'
TRAY_LINK = 'panda_hand_tcp'
"""The body that holds the tray (the end-effector frame of config/robot.yaml)."""
_TASK_CONTACT_BIT = 2
SELF_CONTACT_EXCLUDES = (('panda_link0', 'panda_link1'), ('panda_link5', 'panda_link7'))
SCENE_RGBA = {'table': (0.6, 0.5, 0.4, 1.0), 'obstacle': (0.2, 0.5, 0.8, 1.0),
              'moving': (0.9, 0.7, 0.1, 1.0),
              'tray': (0.8, 0.8, 0.8, 1.0), 'ball': (0.9, 0.3, 0.1, 1.0)}

_GEOM_TYPES = {'box': mujoco.mjtGeom.mjGEOM_BOX, 'sphere': mujoco.mjtGeom.mjGEOM_SPHERE,
               'cylinder': mujoco.mjtGeom.mjGEOM_CYLINDER, 'plane': mujoco.mjtGeom.mjGEOM_PLANE}


def mujoco_size(item: Primitive) -> np.ndarray:
    """Return MuJoCo's geom size (3,) (half extents, radius, half height) of a primitive."""
    size = np.zeros(3)
    if item.shape == 'cylinder':
        size[:2] = item.size[0], item.size[1] / 2
    elif item.shape == 'sphere':
        size[0] = item.size[0]
    else:
        size[:len(item.size)] = item.size / 2
    return size


def build_model(robot: RobotModel, scene: Scene, rotor_inertia) -> mujoco.MjModel:
    """Compile the cell: robot with motors and rotor inertia (n,) kg m^2, plus the scene."""
    rotor_inertia = np.asarray(rotor_inertia, float)
    if rotor_inertia.shape != (robot.dof,):
        raise ValueError(f'rotor_inertia needs {robot.dof} values')
    spec = mujoco.MjSpec.from_file(str(robot.tree.path))
    spec.option.timestep = PHYSICS_TIMESTEP
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_EULER
    for name, inertia, effort in zip(robot.joint_names, rotor_inertia, robot.limits.effort):
        spec.joint(name).armature = inertia
        spec.add_actuator(name=name, target=name, trntype=mujoco.mjtTrn.mjTRN_JOINT,
                          ctrllimited=mujoco.mjtLimited.mjLIMITED_TRUE,
                          ctrlrange=[-effort, effort])
    for first, second in SELF_CONTACT_EXCLUDES:
        spec.add_exclude(bodyname1=first, bodyname2=second)
    for item in scene.objects:
        kind = 'table' if item is scene.table else 'moving' if item.moving else 'obstacle'
        parent = spec.worldbody.add_body(name=item.name, mocap=True) if item.moving else (
            spec.worldbody)
        parent.add_geom(name=item.name, type=_GEOM_TYPES[item.shape], size=mujoco_size(item),
                        pos=item.position, quat=quat_xyzw_to_wxyz(item.orientation),
                        group=MOVING_GEOM_GROUP if item.moving else SCENE_GEOM_GROUP,
                        rgba=SCENE_RGBA[kind])
    if scene.tray is not None:
        _add_tray_and_ball(spec, scene)
    model = spec.compile()
    names = [model.joint(i).name for i in range(model.njnt)]
    extra = [BALL_BODY] if scene.ball is not None else []
    if names != robot.joint_names + extra or model.nu != robot.dof:
        raise ValueError(f'MuJoCo joints {names} do not match the robot model')
    return model


def _add_tray_and_ball(spec: mujoco.MjSpec, scene: Scene) -> None:
    tray, ball = scene.tray, scene.ball
    body = spec.body(TRAY_LINK).add_body(name=TRAY_BODY, pos=tray.position,
                                         quat=quat_xyzw_to_wxyz(tray.orientation))
    body.add_geom(name=TRAY_BODY, type=mujoco.mjtGeom.mjGEOM_BOX,
                  size=[*tray.half_extent, tray.size[2] / 2], pos=[0.0, 0.0, -tray.size[2] / 2],
                  mass=tray.mass, group=TASK_GEOM_GROUP, contype=_TASK_CONTACT_BIT,
                  conaffinity=_TASK_CONTACT_BIT, rgba=SCENE_RGBA['tray'])
    if ball is None:
        return
    body = spec.worldbody.add_body(name=BALL_BODY, pos=[0.0, 0.0, -1.0])
    body.add_freejoint(name=BALL_BODY)
    body.add_geom(name=BALL_BODY, type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[ball.radius, 0, 0],
                  mass=ball.mass, typeinertia=mujoco.mjtGeomInertia.mjINERTIA_SHELL,
                  group=TASK_GEOM_GROUP, contype=_TASK_CONTACT_BIT,
                  conaffinity=_TASK_CONTACT_BIT | 1, rgba=SCENE_RGBA['ball'])
