"""The robot layer against PyBullet and against finite differences (no ROS master)."""
import shutil
import subprocess

import numpy as np
import pybullet
import pytest

from op3_manager import config as cfg
from op3_manager.robot.dls import dls_step
from op3_manager.robot.kdl_tree import KdlChains
from op3_manager.robot.kinematics import Kinematics, cross, inverse_transform, rotation_error

N_RANDOM = 100


def random_configurations(model, n, seed=1):
    rng = np.random.default_rng(seed)
    lo, hi = model.lower_limits(), model.upper_limits()
    return lo + (hi - lo) * rng.random((n, len(lo)))


def quat_matrix(quat):
    return np.array(pybullet.getMatrixFromQuaternion(quat)).reshape(3, 3)


def pose_matrix(pos, quat):
    m = np.eye(4)
    m[:3, :3] = quat_matrix(quat)
    m[:3, 3] = pos
    return m


@pytest.fixture(scope='module')
def bullet(model):
    """A PyBullet DIRECT world with the OP3 floating (never stepped) somewhere off the origin."""
    client = pybullet.connect(pybullet.DIRECT)
    base_pos, base_quat = [0.3, -0.2, 0.6], pybullet.getQuaternionFromEuler([0.1, -0.2, 0.7])
    body = pybullet.loadURDF(cfg.package_path('urdf', 'op3.urdf'), base_pos, base_quat,
                             useFixedBase=False, physicsClientId=client)
    joints, links = {}, {}
    for i in range(pybullet.getNumJoints(body, physicsClientId=client)):
        info = pybullet.getJointInfo(body, i, physicsClientId=client)
        joints[info[1].decode()] = i
        links[info[12].decode()] = i
    yield client, body, joints, links, pose_matrix(base_pos, base_quat)
    pybullet.disconnect(client)


def bullet_state(bullet, model, q):
    """World poses of every link frame and the mass-weighted link CoM, from PyBullet."""
    client, body, joints, links, _ = bullet
    for name, value in zip(model.joint_names, q):
        pybullet.resetJointState(body, joints[name], value, physicsClientId=client)
    poses, moment, mass = {}, np.zeros(3), 0.0
    pos, quat = pybullet.getBasePositionAndOrientation(body, physicsClientId=client)
    m_base = pybullet.getDynamicsInfo(body, -1, physicsClientId=client)[0]
    moment += m_base * np.array(pos)
    mass += m_base
    for name, i in links.items():
        st = pybullet.getLinkState(body, i, computeForwardKinematics=True, physicsClientId=client)
        poses[name] = pose_matrix(st[4], st[5])
        m = pybullet.getDynamicsInfo(body, i, physicsClientId=client)[0]
        moment += m * np.array(st[0])
        mass += m
    return poses, moment / mass, mass


def test_total_mass(model, kin, bullet):
    assert abs(model.total_mass - 3.14747) < 1e-3
    assert abs(kin.total_mass - 3.14747) < 1e-3
    _, _, bullet_mass = bullet_state(bullet, model, model.init_pose())
    assert abs(bullet_mass - 3.14747) < 1e-3


def test_joint_table(model):
    assert len(model.joints) == 20
    assert [j.dxl_id for j in model.joints] == list(range(1, 21))
    assert model.by_name['l_knee'].dxl_id == 14 and model.by_name['head_tilt'].dxl_id == 20
    for j in model.joints:
        assert j.lower < j.init < j.upper, j.name
        assert j.effort == pytest.approx(4.1) and j.velocity == pytest.approx(4.82)
    assert model.by_name['l_hip_pitch'].upper == pytest.approx(0.4 * np.pi)


def test_link_poses_and_com_agree_with_pybullet(model, kin, bullet):
    kdl = KdlChains(model.urdf)
    world_base = bullet[4]
    for q in random_configurations(model, N_RANDOM):
        poses, bullet_com, _ = bullet_state(bullet, model, q)
        frames = kin.frames(q)
        positions = dict(zip(model.joint_names, q))
        for name, world_pose in poses.items():
            ours = world_base @ frames[kin.link_index[name]]
            assert np.abs(ours[:3, 3] - world_pose[:3, 3]).max() < 1e-6, name
            assert np.linalg.norm(rotation_error(world_pose[:3, :3], ours[:3, :3])) < 1e-6, name
        com_world = world_base[:3, :3] @ kin.com(frames=frames) + world_base[:3, 3]
        assert np.abs(com_world - bullet_com).max() < 1e-6
        # KDL chains: body in each sole, and a hand relative to the other sole
        for sole in ('l_sole', 'r_sole'):
            expected = inverse_transform(poses[sole]) @ world_base
            got = kdl.pose(positions, 'body_link', sole)
            assert np.abs(got - expected).max() < 1e-6
        expected = inverse_transform(poses['r_sole']) @ poses['l_el_link']
        assert np.abs(kdl.pose(positions, 'l_el_link', 'r_sole') - expected).max() < 1e-6
        assert np.abs(kin.link_pose(q, 'l_el_link', 'r_sole', frames) - expected).max() < 1e-6


def test_straight_legs_body_height(model, kin):
    q = np.zeros(len(model.joint_names))
    for sole in ('l_sole', 'r_sole'):
        body_in_sole = kin.link_pose(q, 'body_link', sole)
        assert abs(body_in_sole[2, 3] - 0.279) < 1e-3
    com = kin.com(q)
    assert np.allclose(com, [-0.0106, 0.0, -0.0048], atol=1e-3)


def task_vector(kin, q, support):
    """The stacked task's position part, for finite differences: CoM, torso and swing sole."""
    t = kin.support_task(q, support)
    return t.com, t.torso_rotation, t.swing_pose


@pytest.mark.parametrize('support', ['left', 'right'])
def test_jacobians_match_central_differences(model, kin, support):
    eps = 1e-6
    leg_cols = [model.joint_index[n] for n in model.leg_joints]
    for q in random_configurations(model, 10, seed=7):
        task = kin.support_task(q, support)
        for col, qi in enumerate(leg_cols):
            qp, qm = q.copy(), q.copy()
            qp[qi] += eps
            qm[qi] -= eps
            cp, rp, sp = task_vector(kin, qp, support)
            cm, rm, sm = task_vector(kin, qm, support)
            d_com = (cp - cm) / (2 * eps)
            d_torso = rotation_error(rp, rm) / (2 * eps)
            d_swing_lin = (sp[:3, 3] - sm[:3, 3]) / (2 * eps)
            d_swing_ang = rotation_error(sp[:3, :3], sm[:3, :3]) / (2 * eps)
            fd = np.concatenate([d_com, d_torso, d_swing_lin, d_swing_ang])
            assert np.abs(task.jacobian[:, col] - fd).max() < 1e-5, (support, model.leg_joints[col])


def test_kdl_chain_jacobian_matches_differences(model):
    kdl = KdlChains(model.urdf)
    names = kdl.chain_joints('l_sole', 'r_sole')
    assert len(names) == 12
    q = dict(zip(model.joint_names, random_configurations(model, 1, seed=3)[0]))
    jac = kdl.jacobian(q, 'r_sole', 'l_sole')
    eps = 1e-6
    for col, name in enumerate(names):
        qp, qm = dict(q), dict(q)
        qp[name] += eps
        qm[name] -= eps
        tp, tm = kdl.pose(qp, 'r_sole', 'l_sole'), kdl.pose(qm, 'r_sole', 'l_sole')
        fd = np.concatenate([(tp[:3, 3] - tm[:3, 3]) / (2 * eps), rotation_error(tp[:3, :3], tm[:3, :3]) / (2 * eps)])
        assert np.abs(jac[:, col] - fd).max() < 1e-5


def standing_pose(model):
    """A bent-knee standing pose (rad) inside the limits, feet flat."""
    q = np.zeros(len(model.joint_names))
    for side, sign in (('l', 1.0), ('r', -1.0)):
        q[model.joint_index[side + '_hip_pitch']] = -sign * 0.5
        q[model.joint_index[side + '_knee']] = sign * 1.0
        q[model.joint_index[side + '_ank_pitch']] = sign * 0.5
    return q


def solve_task(model, kin, q, target_com, target_swing, support='left', steps=200):
    """Iterate the DLS step on the 12 leg joints towards a CoM and swing-sole position."""
    leg = np.array([model.joint_index[n] for n in model.leg_joints])
    lo, hi = model.lower_limits(model.leg_joints), model.upper_limits(model.leg_joints)
    dt, gains = 0.008, np.full(12, 50.0)
    q = q.copy()
    for _ in range(steps):
        t = kin.support_task(q, support)
        err = np.concatenate([target_com - t.com, rotation_error(np.eye(3), t.torso_rotation),
                              target_swing - t.swing_pose[:3, 3], rotation_error(np.eye(3), t.swing_pose[:3, :3])])
        q[leg] += dt * dls_step(t.jacobian, np.zeros(12), err, gains, q[leg], lo, hi, dt, sigma=1e-3)
    return q, err


def test_dls_reaches_a_reachable_target(model, kin):
    q0 = standing_pose(model)
    t0 = kin.support_task(q0, 'left')
    target_com = t0.com + np.array([0.01, -0.02, -0.01])
    target_swing = t0.swing_pose[:3, 3] + np.array([0.03, -0.01, 0.02])
    q, err = solve_task(model, kin, q0, target_com, target_swing)
    assert np.abs(err[0:3]).max() < 1e-4 and np.abs(err[6:9]).max() < 1e-4


def test_dls_stops_at_joint_limits_for_an_unreachable_target(model, kin):
    q0 = standing_pose(model)
    t0 = kin.support_task(q0, 'left')
    target_com = t0.com + np.array([0.0, 0.0, 0.5])  # half a metre higher than a straight leg allows
    q, err = solve_task(model, kin, q0, target_com, t0.swing_pose[:3, 3])
    leg = [model.joint_index[n] for n in model.leg_joints]
    lo, hi = model.lower_limits(model.leg_joints), model.upper_limits(model.leg_joints)
    assert np.all(q[leg] >= lo - 1e-12) and np.all(q[leg] <= hi + 1e-12)
    assert err[2] > 0.1  # it could not get there, and it did not pretend to


@pytest.mark.skipif(shutil.which('check_urdf') is None, reason='liburdfdom-tools is not installed')
def test_check_urdf_accepts_the_model():
    out = subprocess.run(['check_urdf', cfg.package_path('urdf', 'op3.urdf')], capture_output=True, text=True)
    assert out.returncode == 0 and 'Successfully Parsed XML' in out.stdout


def test_robot_description_drops_only_the_root_links_inertia():
    import xml.etree.ElementTree as ET
    from op3_manager.robot.description import description_for_kdl
    with open(cfg.package_path('urdf', 'op3.urdf')) as f:
        original = ET.fromstring(f.read())
    with open(cfg.package_path('urdf', 'op3.urdf')) as f:
        published = ET.fromstring(description_for_kdl(f.read()))
    inertial = {link.get('name'): link.find('inertial') is not None for link in original.iter('link')}
    kept = {link.get('name'): link.find('inertial') is not None for link in published.iter('link')}
    assert inertial['body_link'] and not kept['body_link']
    others = [name for name in inertial if name != 'body_link']
    assert {k: kept[k] for k in others} == {k: inertial[k] for k in others}
    assert len(list(published.iter('joint'))) == len(list(original.iter('joint')))


@pytest.mark.parametrize('compiled', [True, False])
def test_the_shortcuts_equal_what_they_stand_for_to_the_bit(model, compiled):
    """cross is np.cross, support_com and sole_from_base are support_task's CoM and torso pose,
    to the bit (the walking verdicts rest on it), on joints the kinematics has not seen; with the
    compiled kernels and with numpy's path (where support_com skips the Jacobian)."""
    kin = Kinematics(model, compiled=compiled)
    assert compiled or kin.compiled is None
    rng = np.random.default_rng(11)
    a, b = rng.normal(size=(12, 3)), rng.normal(size=(12, 3))
    assert np.array_equal(cross(a, b), np.cross(a, b)) and np.array_equal(cross(a[0], b[0]), np.cross(a[0], b[0]))
    for q in random_configurations(model, 5, seed=12):
        for support in ('left', 'right'):
            com, rotation = kin.support_com(q + 1e-3, support)       # not kept: made without the Jacobian
            pose = kin.sole_from_base(q + 1e-3, support)
            task = kin.support_task(q + 1e-3, support)
            assert np.array_equal(com, task.com) and np.array_equal(rotation, task.torso_rotation)
            assert np.array_equal(pose[:3, :3], task.torso_rotation)
            assert np.array_equal(pose[:3, 3], task.torso_position)
