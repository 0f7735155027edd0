"""KDL trees and chains built from urdf_parser_py (Debian and PyPI have no Python kdl_parser).

Frames: every pose is a 4x4 homogeneous matrix (metres) of ``link`` in ``reference``.
"""
import numpy as np
import PyKDL as kdl


def _kdl_frame(origin):
    xyz = origin.xyz if origin is not None and origin.xyz is not None else [0.0, 0.0, 0.0]
    rpy = origin.rpy if origin is not None and origin.rpy is not None else [0.0, 0.0, 0.0]
    return kdl.Frame(kdl.Rotation.RPY(*rpy), kdl.Vector(*xyz))


def _kdl_inertia(inertial):
    if inertial is None:
        return kdl.RigidBodyInertia()
    origin = _kdl_frame(inertial.origin)
    i = inertial.inertia
    rot_inertia = kdl.RotationalInertia(i.ixx, i.iyy, i.izz, i.ixy, i.ixz, i.iyz)
    # urdf inertia is about the CoM in the inertial frame; KDL wants it about the link origin
    return origin.M * kdl.RigidBodyInertia(inertial.mass, origin.p, rot_inertia)


def build_tree(robot):
    """A kdl.Tree of a urdf_parser_py Robot, rooted at its root link."""
    tree = kdl.Tree(robot.get_root())
    links = {link.name: link for link in robot.links}
    for joint in robot.joints:
        origin = _kdl_frame(joint.origin)
        if joint.type in ('revolute', 'continuous'):
            axis = kdl.Vector(*joint.axis)
            kjoint = kdl.Joint(joint.name, origin.p, origin.M * axis, kdl.Joint.RotAxis)
        elif joint.type == 'prismatic':
            axis = kdl.Vector(*joint.axis)
            kjoint = kdl.Joint(joint.name, origin.p, origin.M * axis, kdl.Joint.TransAxis)
        else:
            kjoint = kdl.Joint(joint.name, kdl.Joint.Fixed)
        segment = kdl.Segment(joint.child, kjoint, origin, _kdl_inertia(links[joint.child].inertial))
        if not tree.addSegment(segment, joint.parent):
            raise ValueError('cannot add %s to the KDL tree' % joint.child)
    return tree


def frame_to_matrix(frame):
    """A kdl.Frame as a 4x4 numpy matrix."""
    m = np.eye(4)
    for r in range(3):
        for c in range(3):
            m[r, c] = frame.M[r, c]
        m[r, 3] = frame.p[r]
    return m


class KdlChains:
    """Forward kinematics and Jacobians of any link relative to any other, through KDL chains.

    Chains are built on first use and cached; a chain from a sole up to the torso runs its
    leg joints in reverse, as KDL's Tree.getChain does.
    """

    def __init__(self, robot):
        self.tree = build_tree(robot)
        self._chains = {}

    def _chain(self, reference, link):
        key = (reference, link)
        if key not in self._chains:
            chain = self.tree.getChain(reference, link)
            names = [chain.getSegment(i).getJoint().getName() for i in range(chain.getNrOfSegments())
                     if chain.getSegment(i).getJoint().getType() != kdl.Joint.Fixed]
            self._chains[key] = (chain, names, kdl.ChainFkSolverPos_recursive(chain),
                                 kdl.ChainJntToJacSolver(chain))
        return self._chains[key]

    def chain_joints(self, reference, link):
        """Names of the joints between reference and link, in chain order."""
        return list(self._chain(reference, link)[1])

    def pose(self, positions, link, reference):
        """Pose (4x4) of link in reference's frame; positions maps joint name -> rad."""
        chain, names, fk, _ = self._chain(reference, link)
        q = kdl.JntArray(len(names))
        for i, name in enumerate(names):
            q[i] = positions[name]
        frame = kdl.Frame()
        fk.JntToCart(q, frame)
        return frame_to_matrix(frame)

    def jacobian(self, positions, link, reference):
        """6 x n geometric Jacobian (linear; angular) of link's origin in reference's frame,
        columns in chain_joints order."""
        chain, names, _, jac_solver = self._chain(reference, link)
        q = kdl.JntArray(len(names))
        for i, name in enumerate(names):
            q[i] = positions[name]
        jac = kdl.Jacobian(len(names))
        jac_solver.JntToJac(q, jac)
        # KDL's chain Jacobian is expressed in the root frame with the tip as reference point
        return np.array([[jac[r, c] for c in range(len(names))] for r in range(6)])
