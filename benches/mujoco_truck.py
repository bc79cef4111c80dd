"""What the MuJoCo benches share (not a test): a truckride URDF read as MuJoCo needs it,
and the small signal helpers. `mujoco_peer.py` (the thesis truck) and
`mujoco_peer_6x4.py` (the 6x4 tractor) write their MJCF from these."""
import xml.etree.ElementTree as ET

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
