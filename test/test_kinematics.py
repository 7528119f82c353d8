"""Robot model and batched kinematics against MuJoCo, pytorch-kinematics and published figures."""

import contextlib
import io

from conftest import load_test_data
import mujoco
import numpy as np
import pytest
from storm_ros.data import data_path
from storm_ros.robot.kinematics import Kinematics, LinkPose, LinkPoses, pose12_to_matrix
from storm_ros.robot.model import RobotModel
from storm_ros.robot.transforms import matrix_to_quat_xyzw, quat_xyzw_to_matrix
from storm_ros.robot.urdf_tree import read_kinematic_tree, URDFError
import torch

REFERENCE = load_test_data('panda_reference.yaml')


def random_configurations(robot, count, seed=0):
    rng = np.random.default_rng(seed)
    return rng.uniform(robot.limits.lower, robot.limits.upper, (count, robot.dof))


@pytest.fixture(scope='module')
def mujoco_model():
    return mujoco.MjModel.from_xml_path(str(data_path('urdf/panda.urdf')))


def test_every_link_matches_mujoco(robot, mujoco_model):
    q = random_configurations(robot, 1000)
    rotation, position = robot.kinematics().link_poses(torch.tensor(q, dtype=torch.float32))
    data = mujoco.MjData(mujoco_model)
    bodies = [mujoco.mj_name2id(mujoco_model, mujoco.mjtObj.mjOBJ_BODY, link)
              for link in robot.tree.link_names]
    assert min(bodies) >= 0, 'every URDF link must be a MuJoCo body (fusestatic off)'
    worst_position = worst_rotation = 0.0
    for i in range(len(q)):
        data.qpos[:] = q[i]
        mujoco.mj_kinematics(mujoco_model, data)
        worst_position = max(worst_position, np.abs(data.xpos[bodies] - position[i].numpy()).max())
        worst_rotation = max(worst_rotation, np.abs(
            data.xmat[bodies].reshape(-1, 3, 3) - rotation[i].numpy()).max())
    assert worst_position < 1e-5
    assert worst_rotation < 1e-5


def test_every_link_matches_pytorch_kinematics(robot):
    import pytorch_kinematics as pk

    with contextlib.redirect_stderr(io.StringIO()):  # it warns about the <mujoco> tag
        chain = pk.build_chain_from_urdf(robot.tree.path.read_bytes()).to(dtype=torch.float64)
    assert chain.get_joint_parameter_names() == robot.joint_names
    q = torch.tensor(random_configurations(robot, 1000, seed=1))
    theirs = chain.forward_kinematics(q)
    rotation, position = robot.kinematics(dtype=torch.float32).link_poses(q.float())
    for j, link in enumerate(robot.tree.link_names):
        matrix = theirs[link].get_matrix()
        assert torch.allclose(position[:, j].double(), matrix[:, :3, 3], atol=1e-5), link
        assert torch.allclose(rotation[:, j].double(), matrix[:, :3, :3], atol=1e-5), link


def test_one_link_pose_in_numpy_matches_mujoco(robot, mujoco_model):
    data = mujoco.MjData(mujoco_model)
    for link in ('panda_link3', robot.ee_link):
        pose = LinkPose(robot.tree, link)
        body = mujoco.mj_name2id(mujoco_model, mujoco.mjtObj.mjOBJ_BODY, link)
        for q in random_configurations(robot, 50, seed=2):
            data.qpos[:] = q
            mujoco.mj_kinematics(mujoco_model, data)
            rotation, position = pose(q)
            np.testing.assert_allclose(position, data.xpos[body], atol=1e-9)
            np.testing.assert_allclose(rotation, data.xmat[body].reshape(3, 3), atol=1e-9)
    position, quaternion = robot.ee_pose(q)
    np.testing.assert_allclose(quat_xyzw_to_matrix(quaternion), rotation, atol=1e-9)


@pytest.mark.parametrize('case', ['frames_at_zero', 'frames_at_ready'])
def test_published_frames(robot, case):
    reference = REFERENCE[case]
    links = list(reference['frames'])
    expected = np.array([reference['frames'][link] for link in links])
    rotation, position = robot.kinematics(dtype=torch.float64).link_poses(
        torch.tensor([reference['q']], dtype=torch.float64), links)
    np.testing.assert_allclose(position[0].numpy(), expected[:, :3], atol=1e-4)
    expected_rotation = quat_xyzw_to_matrix(np.roll(expected[:, 3:], -1, axis=1))
    np.testing.assert_allclose(rotation[0].numpy(), expected_rotation, atol=2e-4)


def test_fci_example_pose(robot):
    example = REFERENCE['fci_example']
    result = robot.kinematics(dtype=torch.float64)(
        torch.tensor([example['q']], dtype=torch.float64), jacobian=False, spheres=False)
    np.testing.assert_allclose(result.ee_position[0].numpy(), example['hand_tcp'], atol=1e-5)


def test_jacobian_matches_mujoco(robot, mujoco_model):
    q = random_configurations(robot, 200, seed=2)
    jacobian = robot.kinematics()(torch.tensor(q, dtype=torch.float32)).jacobian
    data = mujoco.MjData(mujoco_model)
    body = mujoco.mj_name2id(mujoco_model, mujoco.mjtObj.mjOBJ_BODY, robot.ee_link)
    linear, angular = np.zeros((3, robot.dof)), np.zeros((3, robot.dof))
    for i in range(len(q)):
        data.qpos[:] = q[i]
        mujoco.mj_forward(mujoco_model, data)
        mujoco.mj_jacBody(mujoco_model, data, linear, angular, body)
        np.testing.assert_allclose(jacobian[i].numpy(), np.vstack([linear, angular]), atol=1e-4)


def test_jacobian_matches_finite_differences(robot):
    kinematics = robot.kinematics(dtype=torch.float64)
    q = torch.tensor(random_configurations(robot, 20, seed=3))
    result = kinematics(q)
    step = 1e-6
    for j in range(robot.dof):
        moved = q.clone()
        moved[:, j] += step
        after = kinematics(moved, jacobian=False, spheres=False)
        velocity = (after.ee_position - result.ee_position) / step
        torch.testing.assert_close(velocity, result.jacobian[:, :3, j], atol=1e-5, rtol=0)
        turn = after.ee_rotation @ result.ee_rotation.transpose(1, 2)
        omega = torch.stack([turn[:, 2, 1], turn[:, 0, 2], turn[:, 1, 0]], 1) / step
        torch.testing.assert_close(omega, result.jacobian[:, 3:, j], atol=1e-5, rtol=0)


def test_sphere_centres_follow_their_links(robot):
    q = torch.tensor(random_configurations(robot, 50, seed=4), dtype=torch.float32)
    kinematics = robot.kinematics()
    centres = kinematics(q).sphere_centers
    links = list(robot.spheres.link)
    rotation, position = kinematics.link_poses(q, links)
    expected = (rotation @ torch.tensor(robot.spheres.center, dtype=torch.float32)[..., None])
    torch.testing.assert_close(centres, expected[..., 0] + position, atol=1e-6, rtol=0)


def test_limits_equal_published_table(robot):
    table = REFERENCE['joint_limits']
    for field, values in table.items():
        np.testing.assert_array_equal(getattr(robot.limits, field), values, err_msg=field)
    assert robot.joint_names == [f'panda_joint{i}' for i in range(1, 8)]


def test_ready_pose_is_published(robot):
    np.testing.assert_allclose(robot.ready, REFERENCE['frames_at_ready']['q'], atol=1e-12)


TILTED_JOINTS = [  # name, type, parent, child, origin xyz, origin rpy, axis, limit
    ('shoulder', 'revolute', 'base', 'upper', '0.1 0 0.3', '0.3 0 0', '0 1 0', 2.0),
    ('slide', 'prismatic', 'upper', 'slider', '0 0.2 0.1', '0 0.5 0.2', '0.6 0 0.8', 0.2),
    ('wrist', 'revolute', 'slider', 'tip', '0 0 0.15', '0 0 0', '1 1 0', 2.0),
    ('elbow', 'revolute', 'upper', 'side', '0.05 0 0', '0 0 1.0', '0 0 1', 2.0)]


def tilted_arm_urdf() -> str:
    """Return a URDF of TILTED_JOINTS: two branches off upper, unit inertias (for MuJoCo)."""
    inertia = ('<inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" '
               'ixz="0" iyz="0"/></inertial>')
    links = ['<link name="base"/>'] + [f'<link name="{j[3]}">{inertia}</link>'
                                       for j in TILTED_JOINTS]
    joints = [f'<joint name="{name}" type="{kind}"><parent link="{parent}"/>'
              f'<child link="{child}"/><origin xyz="{xyz}" rpy="{rpy}"/><axis xyz="{axis}"/>'
              f'<limit lower="{-limit}" upper="{limit}" effort="1" velocity="1"/></joint>'
              for name, kind, parent, child, xyz, rpy, axis, limit in TILTED_JOINTS]
    return '<robot name="tilted">' + ''.join(links + joints) + '</robot>'


def test_tilted_axes_prismatic_joints_and_branches_match_mujoco(tmp_path):
    """Axes off z (the extra column map), a prismatic joint and a branch, in torch and numpy."""
    path = tmp_path / 'tilted.urdf'
    path.write_text(tilted_arm_urdf())
    tree = read_kinematic_tree(path)
    model = mujoco.MjModel.from_xml_path(str(path))
    data = mujoco.MjData(model)
    q = np.random.default_rng(1).uniform(-1.0, 1.0, (50, len(tree.joints))) * [1, 0.2, 1, 1]
    chain = Kinematics(tree, dtype=torch.float64)
    links = [joint[3] for joint in TILTED_JOINTS]
    rotation, position = (x.numpy() for x in pose12_to_matrix(
        LinkPoses(chain, links)(chain.frames(torch.as_tensor(q)))))
    for i in range(len(q)):
        data.qpos[:] = [q[i, tree.joint_names.index(mujoco.mj_id2name(
            model, mujoco.mjtObj.mjOBJ_JOINT, j))] for j in range(model.njnt)]
        mujoco.mj_kinematics(model, data)
        for k, link in enumerate(links):
            body = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, link)
            expected = np.concatenate([data.xmat[body], data.xpos[body]])
            for got in ((rotation[i, k], position[i, k]), LinkPose(tree, link)(q[i])):
                np.testing.assert_allclose(np.concatenate([got[0].ravel(), got[1]]), expected,
                                           atol=1e-9, err_msg=link)


def test_missing_urdf_names_the_file(tmp_path):
    path = tmp_path / 'nowhere.urdf'
    with pytest.raises(URDFError, match=str(path)):
        RobotModel.load(urdf=path)


def test_malformed_urdf_names_the_file(tmp_path):
    path = tmp_path / 'broken.urdf'
    path.write_text('<robot name="x"><link name="a"></robot>')
    with pytest.raises(URDFError, match=str(path)):
        RobotModel.load(urdf=path)


def test_quaternion_round_trip():
    rng = np.random.default_rng(5)
    quat = rng.normal(size=(500, 4))
    quat /= np.linalg.norm(quat, axis=1, keepdims=True)
    quat[quat[:, 3] < 0] *= -1
    matrices = quat_xyzw_to_matrix(quat)
    np.testing.assert_allclose(matrix_to_quat_xyzw(matrices), quat, atol=1e-9)
    one_by_one = [matrix_to_quat_xyzw(m) for m in matrices]  # the single-matrix path
    np.testing.assert_allclose(one_by_one, quat, atol=1e-9)
    with pytest.raises(ValueError):
        quat_xyzw_to_matrix([0, 0, 0, 0])
