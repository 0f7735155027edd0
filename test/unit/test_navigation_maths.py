"""Goal-directed walking, pure maths: the turned ZMP box made axis-aligned, plans from steps."""
import math

import numpy as np
import pytest

from op3_manager import config as cfg
from op3_manager.modules.footsteps import Footstep, gait_plan, inscribed_box, sampled_zmp_boxes
from op3_manager.modules.planner import StepLimits, foot_beside, plan_to_goal
from op3_manager.modules.walking_params import WalkingParams

WALK = cfg.load_yaml('walking.yaml')
LIMITS = StepLimits.from_config(WALK['planner'])


@pytest.mark.parametrize('yaw', [0.0, 0.1, 0.35, math.pi / 4, 1.2, math.pi / 2, -0.7, 3.0])
@pytest.mark.parametrize('half', [(0.025, 0.025), (0.04, 0.02)])
def test_the_aligned_box_fits_inside_the_turned_one_and_touches_it(yaw, half):
    a, b = half
    box = inscribed_box(half, yaw)
    c, s = math.cos(yaw), math.sin(yaw)
    corners = np.array([[sx * box[0], sy * box[1]] for sx in (-1, 1) for sy in (-1, 1)])
    local = corners @ np.array([[c, -s], [s, c]])          # world -> the turned box's axes
    assert np.all(np.abs(local[:, 0]) <= a + 1e-12) and np.all(np.abs(local[:, 1]) <= b + 1e-12)
    # the largest scaled box: a corner reaches the turned box's edge
    assert np.max(np.maximum(np.abs(local[:, 0]) / a, np.abs(local[:, 1]) / b)) == pytest.approx(1.0)


def test_a_square_box_shrinks_by_root_two_at_45_degrees_and_not_at_all_unturned():
    assert inscribed_box((0.025, 0.025), 0.0) == pytest.approx([0.025, 0.025])
    assert inscribed_box((0.025, 0.025), math.pi / 4) == pytest.approx([0.025 / math.sqrt(2)] * 2)
    assert inscribed_box((0.025, 0.025), math.pi / 2) == pytest.approx([0.025, 0.025])


def test_a_turning_plan_has_its_boxes_follow_the_support_foot():
    left, right = Footstep('left', 0.0, 0.0475), Footstep('right', 0.0, -0.0475)
    steps = plan_to_goal(left, right, (0.0, 0.0, math.pi / 2), LIMITS)
    plan = gait_plan(left, right, steps, WalkingParams.from_config(WALK['walking']))
    assert plan.first_support == ('right' if steps[0].side == 'left' else 'left')
    boxes = sampled_zmp_boxes(plan, 0.008, 10, WALK['walking']['zmp_box'])
    expected = [inscribed_box(WALK['walking']['zmp_box'], plan.zmp_reference_yaw(k * 0.008)) for k in range(len(boxes))]
    assert np.allclose(boxes, expected)
    assert boxes.min() < 0.025 - 1e-4    # some samples turned
    assert np.allclose(boxes[0], [0.025, 0.025])


def test_the_closing_foot_stands_beside_the_support_foot():
    support = Footstep('left', 0.3, 0.2, math.pi / 2)
    right = foot_beside(support, 'right', 0.095)
    assert (right.x, right.y, right.yaw) == pytest.approx((0.395, 0.2, math.pi / 2))


def test_a_goal_pose_is_carried_into_odom_by_the_transform_tf_gives():
    """transformed_pose(T of B in A, pose in B) is the pose in A: B turned 90 deg and 1 m ahead."""
    import math
    from geometry_msgs.msg import Pose, Transform
    from op3_manager.ros.navigation import transformed_pose
    t = Transform()
    t.translation.x, t.rotation.z, t.rotation.w = 1.0, math.sin(math.pi / 4), math.cos(math.pi / 4)
    pose = Pose()
    pose.position.x, pose.position.y = 0.5, 0.2
    pose.orientation.z, pose.orientation.w = math.sin(math.pi / 8), math.cos(math.pi / 8)
    out = transformed_pose(t, pose)
    assert (out.position.x, out.position.y) == pytest.approx((1.0 - 0.2, 0.5))
    yaw = 2 * math.atan2(out.orientation.z, out.orientation.w)
    assert yaw == pytest.approx(math.pi / 2 + math.pi / 4)
