"""Rigid-body dynamics against an outside reference: Pinocchio (PyPI `pin`), on every robot of
PyPI's `example-robot-data` that trowel loads and on seeded random URDF trees with prismatic,
continuous, fixed and oblique-axis joints, rotated inertial frames and massless links.

Forward kinematics of every frame both name, frame Jacobians (world-aligned and local), RNEA,
CRBA and ABA agree to 1e-9 (relative to the size of the reference, with a 1e-9 floor), and the
joint order is Pinocchio's, so a q vector means the same in both.
"""

import importlib.metadata
import pathlib

import numpy as np
import pytest

import trowel

pin = pytest.importorskip("pinocchio")

TOL = 1e-9


def _robots_dir() -> pathlib.Path:
    dist = importlib.metadata.distribution("example-robot-data")
    return pathlib.Path(dist.locate_file("cmeel.prefix/share/example-robot-data/robots"))


ROBOTS = sorted(_robots_dir().rglob("*.urdf"))
# These are the names the issue asks for by name: they must load, not be skipped.
REQUIRED = {"ur5_robot.urdf", "panda.urdf", "z1.urdf", "xarm7.urdf", "solo12.urdf", "talos_reduced.urdf"}


def close(actual, expected, what):
    actual, expected = np.asarray(actual), np.asarray(expected)
    assert actual.shape == expected.shape, f"{what}: shape {actual.shape} vs {expected.shape}"
    scale = max(1.0, float(np.abs(expected).max(initial=0.0)))
    err = float(np.abs(actual - expected).max(initial=0.0))
    assert err <= TOL * scale, f"{what}: max error {err:.3e} (scale {scale:.3e})"


def pin_q(model, q):
    """trowel's q (one angle per continuous joint) as Pinocchio's (cos, sin per continuous joint)."""
    out = []
    for joint, x in zip(list(model.joints)[1:], q):
        out.extend([np.cos(x), np.sin(x)] if joint.nq == 2 else [x])
    return np.array(out)


def compare(path: str, seed: int, states: int = 3):
    robot = trowel.Robot.from_urdf(path)
    model = pin.buildModelFromUrdf(path)
    data = model.createData()
    assert robot.joint_names == list(model.names)[1:], "joint order differs from Pinocchio's"
    assert robot.nv == model.nv
    if model.nv == 0:
        # A rigid body with no joint (a drone's frame): nothing moves. Pinocchio's Jacobian
        # routines crash on such a model, so only trowel's empty answers are checked.
        empty = np.zeros(0)
        assert robot.rnea(empty, empty, empty).shape == (0,) and robot.crba(empty).shape == (0, 0)
        return
    names = [f.name for f in model.frames]
    shared = [n for n in robot.frame_names if names.count(n) == 1 and n != "universe"]
    assert shared, "no frame to compare"
    rng = np.random.default_rng(seed)
    lower, upper = np.array(model.lowerPositionLimit), np.array(model.upperPositionLimit)
    for _ in range(states):
        q = rng.uniform(-1.5, 1.5, robot.nv)
        # Pinocchio's limits are per nq coordinate; stay inside finite ones for revolute/prismatic.
        k = 0
        for i, joint in enumerate(list(model.joints)[1:]):
            if joint.nq == 1 and np.isfinite(lower[k]) and np.isfinite(upper[k]) and upper[k] > lower[k]:
                q[i] = rng.uniform(lower[k], upper[k])
            k += joint.nq
        v, a = rng.uniform(-1, 1, (2, robot.nv))
        qp = pin_q(model, q)
        pin.forwardKinematics(model, data, qp)
        pin.updateFramePlacements(model, data)
        pin.computeJointJacobians(model, data, qp)
        for name in shared:
            fid = model.getFrameId(name)
            close(robot.forward_kinematics(q, name), data.oMf[fid].homogeneous, f"{path}: FK of {name}")
            close(robot.frame_jacobian(q, name), pin.getFrameJacobian(model, data, fid, pin.LOCAL_WORLD_ALIGNED), f"{path}: world Jacobian of {name}")
            close(robot.frame_jacobian(q, name, local=True), pin.getFrameJacobian(model, data, fid, pin.LOCAL), f"{path}: local Jacobian of {name}")
        tau = pin.rnea(model, data, qp, v, a)
        close(robot.rnea(q, v, a), tau, f"{path}: RNEA")
        m = pin.crba(model, data, qp)
        m = np.triu(m) + np.triu(m, 1).T
        close(robot.crba(q), m, f"{path}: CRBA")
        close(robot.aba(q, v, tau), pin.aba(model, data, qp, v, tau), f"{path}: ABA")
        # Both order a body's 10 parameters [m, m c, I_xx, I_xy, I_yy, I_xz, I_yz, I_zz] (about
        # the joint frame); trowel appends (f_c, f_v) per joint, which Pinocchio has no column for.
        w = robot.joint_torque_regressor(q, v, a)
        close(w[:, : 10 * robot.nv], pin.computeJointTorqueRegressor(model, data, qp, v, a), f"{path}: regressor")


def _loadable():
    ok, skipped = [], {}
    for path in ROBOTS:
        try:
            trowel.Robot.from_urdf(str(path))
            ok.append(path)
        except (trowel.TrowelError, OSError) as e:
            skipped[path.name] = str(e)
    return ok, skipped


LOADABLE, SKIPPED = _loadable()


def test_the_named_robots_load_and_most_of_the_collection_does():
    loaded = {p.name for p in LOADABLE}
    assert REQUIRED <= loaded, f"skipped: { {n: SKIPPED[n] for n in REQUIRED - loaded} }"
    assert len(LOADABLE) >= 40, SKIPPED


@pytest.mark.parametrize("path", LOADABLE, ids=lambda p: str(p.relative_to(_robots_dir())))
def test_example_robot_data_matches_pinocchio(path):
    compare(str(path), seed=len(path.name))


def _inertial(rng, massless=False):
    if massless:
        return ""
    mass = rng.uniform(0.2, 3.0)
    dims = rng.uniform(0.02, 0.3, 3)
    d = mass / 12.0 * np.array([dims[1] ** 2 + dims[2] ** 2, dims[0] ** 2 + dims[2] ** 2, dims[0] ** 2 + dims[1] ** 2])
    # A full inertia tensor (off-diagonal terms) in an inertial frame that is itself rotated.
    r = pin.rpy.rpyToMatrix(*rng.uniform(-np.pi, np.pi, 3))
    i = r @ np.diag(d) @ r.T
    xyz, rpy = rng.uniform(-0.1, 0.1, 3), rng.uniform(-np.pi, np.pi, 3)
    return (f'<inertial><origin xyz="{xyz[0]:.17g} {xyz[1]:.17g} {xyz[2]:.17g}" rpy="{rpy[0]:.17g} {rpy[1]:.17g} {rpy[2]:.17g}"/>'
            f'<mass value="{mass:.17g}"/><inertia ixx="{i[0,0]:.17g}" ixy="{i[0,1]:.17g}" ixz="{i[0,2]:.17g}" '
            f'iyy="{i[1,1]:.17g}" iyz="{i[1,2]:.17g}" izz="{i[2,2]:.17g}"/></inertial>')


def random_tree(seed: int) -> str:
    """A seeded random kinematic tree: every joint type trowel supports, oblique axes, joint names
    whose alphabetical order differs from the file's, and a few massless moving links that carry
    massive children."""
    rng = np.random.default_rng(seed)
    n = int(rng.integers(5, 11))
    kinds = ["revolute", "continuous", "prismatic", "fixed"]
    links = ['<link name="base"/>']
    joints = []
    parents = ["base"]
    leaf_kinds = {}
    for k in range(n):
        parent = parents[int(rng.integers(0, len(parents)))]
        kind = kinds[int(rng.integers(0, 4))]
        name = f"l{k}"
        axis = rng.normal(size=3)
        axis /= np.linalg.norm(axis)
        if k % 3 == 0:
            axis = np.eye(3)[int(rng.integers(0, 3))] * (1 if rng.random() < 0.5 else -1)
        xyz, rpy = rng.uniform(-0.3, 0.3, 3), rng.uniform(-np.pi, np.pi, 3)
        limit = '<limit lower="-2" upper="2" effort="10" velocity="3"/>' if kind in ("revolute", "prismatic") else ""
        # Reverse-alphabetical joint names: Pinocchio orders a link's children by name.
        jname = f"j{chr(ord('z') - k)}{k}"
        joints.append(f'<joint name="{jname}" type="{kind}"><parent link="{parent}"/><child link="{name}"/>'
                      f'<origin xyz="{xyz[0]:.17g} {xyz[1]:.17g} {xyz[2]:.17g}" rpy="{rpy[0]:.17g} {rpy[1]:.17g} {rpy[2]:.17g}"/>'
                      f'<axis xyz="{axis[0]:.17g} {axis[1]:.17g} {axis[2]:.17g}"/>{limit}</joint>')
        leaf_kinds[name] = kind
        links.append((name, kind))
        parents.append(name)
    # A link is massless only when it is moved and has a child to carry; its child gets mass.
    has_child = {p for j in joints for p in [j.split('<parent link="')[1].split('"')[0]]}
    out = []
    for item in links:
        if isinstance(item, str):
            out.append(item)
            continue
        name, kind = item
        massless = kind != "fixed" and name in has_child and rng.random() < 0.3
        out.append(f'<link name="{name}">{_inertial(rng, massless)}</link>')
    return f'<?xml version="1.0"?><robot name="random_{seed}">' + "".join(out) + "".join(joints) + "</robot>"


@pytest.mark.parametrize("seed", range(12))
def test_random_trees_match_pinocchio(seed, tmp_path):
    path = tmp_path / f"tree_{seed}.urdf"
    path.write_text(random_tree(seed))
    try:
        trowel.Robot.from_urdf(str(path))
    except trowel.TrowelError as e:
        # A massless subtree is singular; the generator avoids it, so nothing else may fail.
        pytest.fail(f"seed {seed}: {e}")
    compare(str(path), seed=seed, states=4)
