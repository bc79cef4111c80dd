"""What the MuJoCo benches share (not a test): a truckride URDF read as MuJoCo needs it,
its linearisation by MuJoCo, and the small signal helpers. `mujoco_peer.py` (the thesis truck) and
`mujoco_peer_6x4.py` (the 6x4 tractor) write their MJCF from these."""
import xml.etree.ElementTree as ET

import mujoco
import numpy as np


def floats(text):
    return [float(v) for v in text.split()]


def urdf_model(path):
    """Links (mass, CG offset, inertia) and joints (type, parent, child, origin, axis)."""
    robot = ET.parse(path).getroot()
    links = {}
    for link in robot.findall("link"):
        inertial = link.find("inertial")
        if inertial is None:
            continue
        origin = inertial.find("origin")
        i = inertial.find("inertia").attrib
        links[link.get("name")] = {
            "mass": float(inertial.find("mass").get("value")),
            "cg": floats(origin.get("xyz")) if origin is not None else [0.0, 0.0, 0.0],
            "inertia": [float(i[k]) for k in ("ixx", "iyy", "izz", "ixy", "ixz", "iyz")],
        }
    joints = {}
    for joint in robot.findall("joint"):
        origin = joint.find("origin")
        axis = joint.find("axis")
        joints[joint.find("child").get("link")] = {
            "type": joint.get("type"),
            "parent": joint.find("parent").get("link"),
            "xyz": np.array(floats(origin.get("xyz"))),
            "rpy": floats(origin.get("rpy")) if origin.get("rpy") else [0.0, 0.0, 0.0],
            "axis": floats(axis.get("xyz")) if axis is not None else None,
        }
    return links, joints


def origin_of(link, joints):
    """A link's origin in the vehicle frame (the shipped truck's joints do not rotate)."""
    if link == "world":
        return np.zeros(3)
    j = joints[link]
    assert j["rpy"] == [0.0, 0.0, 0.0], f"{link}: a rotated joint frame"
    return origin_of(j["parent"], joints) + j["xyz"]


def rms(x):
    return float(np.sqrt(np.mean(np.asarray(x) ** 2)))


def mujoco_modes(xml):
    """MuJoCo's linearisation of the model at rest: the accelerations' central differences
    in position (on the joints' tangent space) and velocity, and the eigenvalues of the
    first-order system, as (undamped Hz, damping ratio), the rigid motions left out."""
    model = mujoco.MjModel.from_xml_string(xml)
    data = mujoco.MjData(model)
    nv, eps = model.nv, 1e-6

    def acceleration(dq, v):
        data.qpos[:] = model.qpos0
        mujoco.mj_integratePos(model, data.qpos, dq, 1.0)
        data.qvel[:] = v
        mujoco.mj_forward(model, data)
        return data.qacc.copy()

    k, c, zero = np.zeros((nv, nv)), np.zeros((nv, nv)), np.zeros(nv)
    for j in range(nv):
        e = np.zeros(nv)
        e[j] = eps
        k[:, j] = (acceleration(e, zero) - acceleration(-e, zero)) / (2 * eps)
        c[:, j] = (acceleration(zero, e) - acceleration(zero, -e)) / (2 * eps)
    a = np.block([[np.zeros((nv, nv)), np.eye(nv)], [k, c]])
    lam = [x for x in np.linalg.eigvals(a) if abs(x) > 1e-3 and x.imag >= -1e-12]
    return [(abs(x) / (2 * np.pi), -x.real / abs(x)) for x in lam]
