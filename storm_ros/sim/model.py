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
"""

import mujoco
import numpy as np
from storm_ros.robot.model import RobotModel
from storm_ros.robot.transforms import quat_xyzw_to_wxyz
from storm_ros.sim.scene import Primitive, Scene

PHYSICS_TIMESTEP = 0.001
ROBOT_GEOM_GROUP, SCENE_GEOM_GROUP = 0, 2
"""MuJoCo geom groups: the URDF's collision geoms stay in group 0, scene objects go to 2."""
SELF_CONTACT_EXCLUDES = (('panda_link0', 'panda_link1'), ('panda_link5', 'panda_link7'))
SCENE_RGBA = {'table': (0.6, 0.5, 0.4, 1.0), 'obstacle': (0.2, 0.5, 0.8, 1.0)}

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
        kind = 'table' if item is scene.table else 'obstacle'
        spec.worldbody.add_geom(name=item.name, type=_GEOM_TYPES[item.shape],
                                size=mujoco_size(item), pos=item.position, group=SCENE_GEOM_GROUP,
                                quat=quat_xyzw_to_wxyz(item.orientation), rgba=SCENE_RGBA[kind])
    model = spec.compile()
    names = [model.joint(i).name for i in range(model.njnt)]
    if names != robot.joint_names or model.nq != robot.dof:
        raise ValueError(f'MuJoCo joints {names} do not match the robot model')
    return model
