"""What the robot looks like: its URDF visuals, or a stick figure when the URDF has none."""

from __future__ import annotations

import coal
import numpy as np
import pinocchio as pin

from biped_gaits import Biped

STICK_RADIUS = 0.015
"""Radius of a stick-figure segment, m."""
JOINT_RADIUS = 0.03
"""Radius of a stick-figure joint ball, m."""
TORSO_HEIGHT = 0.6
"""Length of the stick-figure torso as a fraction of the leg length."""
COLORS = {"torso": (0.20, 0.45, 0.80, 1.0), "left": (0.85, 0.35, 0.15, 1.0), "right": (0.95, 0.70, 0.20, 1.0)}
"""RGBA of the stick figure: the shipped URDFs' torso blue, left-leg orange and right-leg yellow."""


def visual_model(robot: Biped) -> pin.GeometryModel:
    """The robot's visual geometry from its URDF, or ``stick_figure(robot)`` when the URDF has no visuals.

    Read from ``robot.description``, the text its model was built from (limits filled in, meshes resolved).
    """
    geometry = pin.buildGeomFromUrdfString(robot.model, robot.description, pin.GeometryType.VISUAL)
    return geometry if geometry.ngeoms > 0 else stick_figure(robot)


def stick_figure(robot: Biped) -> pin.GeometryModel:
    """Cylinders from every joint to its children and along each sole, balls at the joints, a torso stick.

    Colours: torso blue, left leg orange, right leg yellow (``COLORS``).
    """
    model = robot.model
    geometry = pin.GeometryModel()
    side_of = {index: side for side, leg in robot.legs.items() for index in leg.joints}

    def add(name: str, joint: int, placement: pin.SE3, shape: coal.ShapeBase) -> None:
        body = pin.GeometryObject(name, joint, placement, shape)
        body.meshColor = np.array(COLORS[side_of.get(int(model.joints[joint].idx_v), "torso")])
        geometry.addGeometryObject(body)

    def segment(name: str, joint: int, start: np.ndarray, end: np.ndarray) -> None:
        length = float(np.linalg.norm(end - start))
        if length < 1e-6:
            return
        rotation = pin.Quaternion.FromTwoVectors(np.array([0.0, 0.0, 1.0]), (end - start) / length).matrix()
        add(name, joint, pin.SE3(rotation, 0.5 * (start + end)), coal.Cylinder(STICK_RADIUS, length))

    def ball(name: str, joint: int) -> None:
        add(name, joint, pin.SE3.Identity(), coal.Sphere(JOINT_RADIUS))

    base = model.getJointId("planar_base")
    segment("torso_stick", base, np.zeros(3), np.array([0.0, 0.0, TORSO_HEIGHT * robot.leg_length]))
    ball("torso_ball", base)
    for joint in range(base + 1, model.njoints):
        segment(f"{model.names[joint]}_stick", int(model.parents[joint]), np.zeros(3),
                model.jointPlacements[joint].translation)
        ball(f"{model.names[joint]}_ball", joint)
    for side, leg in robot.legs.items():
        toe, heel = model.frames[leg.toe_frame], model.frames[leg.heel_frame]
        ankle = int(toe.parentJoint)
        segment(f"{side}_sole", ankle, heel.placement.translation, toe.placement.translation)
        segment(f"{side}_heel_stick", ankle, np.zeros(3), heel.placement.translation)
        segment(f"{side}_toe_stick", ankle, np.zeros(3), toe.placement.translation)
    return geometry
