"""Draw a walk in meshcat: the robot, the ground, the ground forces as arrows, the ZMP, a camera that follows.

Works on any ``meshcat.Visualizer``: one talking to a live server, or one recording the scene for a
self-contained page (``viz.static_page``). The motion is a ``meshcat.animation.Animation`` at the walk's frame
rate, so meshcat's animation controls (play, pause, time slider, speed) play it at its real speed.
"""

from __future__ import annotations

import meshcat
import meshcat.geometry as mg
import numpy as np
import pinocchio as pin
from meshcat.animation import Animation, AnimationFrameVisualizer
from pinocchio.visualize import MeshcatVisualizer
from pinocchio.visualize.meshcat_visualizer import applyScalingOnHomegeneousTransform

from biped_gaits import Biped

from .animation import SIDES, Walk
from .robot_geometry import visual_model

FORCE_SCALE = 1e-3
"""Arrow length per newton of ground force, m/N (the weight of a 56 kg robot is a 0.55 m arrow)."""
FRONT = -0.15
"""y of the arrows and the ZMP marker, m: in front of the robot as the camera sees it (the camera is at −y)."""
GROUND_THICKNESS = 0.02
"""Thickness of the ground slab, m; its top is z = 0."""
BACKGROUND = [0.96, 0.96, 0.96]
"""RGB (0 to 1) of the page background: a plain light grey, unlike every colour of the scene."""
ARROW_COLOR = 0x2CA02C
ZMP_COLOR = 0x9467BD
GROUND_COLOR = 0x9A9A9A
MARK_COLOR = 0x5A5A5A
MARK_SPACING = 0.5
"""Distance between the dark lines across the ground, m: they show the walk while the camera follows the robot."""
MARK_WIDTH = 0.02
"""Width of a ground line along x, m."""
HIDDEN = 1e-6
"""Scale of an arrow whose foot is off the ground (meshcat animates transforms, not visibility)."""
ROBOT_NODE = "robot"
CAMERA_ASPECT = 16 / 9
"""Width over height of the view the camera distance is chosen for."""
CAMERA_HALF_ANGLE = np.radians(37.5)
"""Half the vertical field of view of meshcat's default camera (75 degrees)."""
VIEW_STEPS = 3.0
"""Step lengths the view spans along x (besides the robot's height): the robot and a step on either side."""
VIEW_MARGIN = 1.5
"""The view's height over the robot's (or its width over VIEW_STEPS steps, whichever is wider)."""


def draw(viewer: meshcat.Visualizer, robot: Biped, motion: Walk, repetitions: int = 1) -> None:
    """Put the robot, ground, arrows, ZMP and camera into ``viewer`` and animate them along ``motion``.

    Args:
        viewer: the meshcat visualizer to draw into.
        robot: the robot of the walk.
        motion: the frames to play.
        repetitions: how many times the animation plays before it stops.

    """
    viewer["/Background"].set_property("top_color", BACKGROUND)
    viewer["/Background"].set_property("bottom_color", BACKGROUND)
    viewer["/Grid"].set_property("visible", False)
    viewer["/Axes"].set_property("visible", False)
    display = MeshcatVisualizer(robot.model, visual_model=visual_model(robot))
    display.initViewer(viewer=viewer)
    display.loadViewerModel(rootNodeName=ROBOT_NODE)
    display.display(motion.q[0])
    low, high = _extent(robot, motion)
    _ground(viewer, low - 1.0, high + 1.0)
    for side in SIDES:
        _arrow(viewer[f"forces/{side}"])
    viewer["zmp"].set_object(mg.Sphere(0.025), mg.MeshLambertMaterial(color=ZMP_COLOR))
    offsets = view_offsets(motion)
    _camera(viewer, robot, motion, offsets[0])
    viewer.set_animation(_animation(viewer, display, motion, offsets), play=True, repetitions=repetitions)


def _extent(robot: Biped, motion: Walk) -> tuple[float, float]:
    """Smallest and largest x the robot reaches in the walk (its base and its feet), m."""
    xs = [motion.q[:, 0]] + [motion.contact_point[side][:, 0] for side in SIDES]
    foot = max(robot.legs["left"].toe_length, robot.legs["left"].heel_length)
    return float(min(x.min() for x in xs)) - foot, float(max(x.max() for x in xs)) + foot


def _ground(viewer: meshcat.Visualizer, low: float, high: float) -> None:
    """The ground slab from x = low to high (m), its top at z = 0, with a dark line across it every MARK_SPACING."""
    viewer["ground"].set_object(mg.Box([high - low, 1.0, GROUND_THICKNESS]),
                                mg.MeshLambertMaterial(color=GROUND_COLOR))
    viewer["ground"].set_transform(_translation([0.5 * (low + high), 0.0, -0.5 * GROUND_THICKNESS]))
    mark = mg.Box([MARK_WIDTH, 1.0, 0.002])
    for index in range(int(np.ceil(low / MARK_SPACING)), int(np.floor(high / MARK_SPACING)) + 1):
        viewer[f"ground_marks/{index}"].set_object(mark, mg.MeshLambertMaterial(color=MARK_COLOR))
        viewer[f"ground_marks/{index}"].set_transform(_translation([index * MARK_SPACING, 0.0, 0.0]))


def _arrow(node: meshcat.Visualizer) -> None:
    """A unit arrow along the node's +y: a shaft of 0.8 and a head of 0.2 (scaled along y to the force)."""
    material = mg.MeshLambertMaterial(color=ARROW_COLOR)
    node["shaft"].set_object(mg.Cylinder(0.8, radius=0.012), material)
    node["shaft"].set_transform(_translation([0.0, 0.4, 0.0]))
    node["head"].set_object(mg.Cylinder(0.2, radiusTop=0.0, radiusBottom=0.035), material)
    node["head"].set_transform(_translation([0.0, 0.9, 0.0]))
    node.set_property("scale", [HIDDEN] * 3)


def view_offsets(motion: Walk) -> np.ndarray:
    """(M, 3) shift of the scene at each frame, m: the point the camera follows brought to the world origin.

    meshcat's camera always looks at the world origin, so following the robot is shifting the scene under it.
    The point followed advances at the walk's mean speed (step length per half step) from the base's start, at
    half the robot's height: the view glides with the robot instead of jerking with its base.
    """
    height = 2.0 * float(motion.q[:, 1].max())  # about the robot's height: twice the hip height
    followed = motion.q[0, 0] + motion.step_length / motion.duration * motion.t
    return np.column_stack([-followed, np.zeros_like(followed), np.full_like(followed, -0.5 * height)])


def _camera(viewer: meshcat.Visualizer, robot: Biped, motion: Walk, offset: np.ndarray) -> None:
    """Look at the robot from the side (from −y), far enough to see its height and ``VIEW_STEPS`` steps.

    The camera lives in a frame turned +90 degrees about x, where (0, 0, d) is the world (0, −d, 0); the scene
    starts shifted by ``offset`` (``view_offsets``, animated with the walk).
    """
    height = -2.0 * float(offset[2])
    foot = robot.legs["left"].toe_length + robot.legs["left"].heel_length
    span = VIEW_STEPS * motion.step_length + foot
    distance = VIEW_MARGIN * max(height, span / CAMERA_ASPECT) / (2.0 * np.tan(CAMERA_HALF_ANGLE))
    viewer.set_transform(_translation(list(offset)))
    viewer["/Cameras/default/rotated/<object>"].set_property("position", [0.0, 0.0, float(distance)])


def _animation(viewer: meshcat.Visualizer, display: MeshcatVisualizer, motion: Walk, offsets: np.ndarray
               ) -> Animation:
    """Keyframes of the scene's shift (``offsets``), every robot body, arrow and the ZMP marker, one a frame."""
    animation = Animation(default_framerate=motion.fps)
    model, data = display.model, display.data
    geometry, geometry_data = display.visual_model, display.visual_data
    for frame, q in enumerate(motion.q):
        keys = animation.at_frame(viewer, frame)
        keys.set_transform(_translation(list(offsets[frame])))
        pin.forwardKinematics(model, data, q)
        pin.updateGeometryPlacements(model, data, geometry, geometry_data)
        for index, body in enumerate(geometry.geometryObjects):
            placement = applyScalingOnHomegeneousTransform(geometry_data.oMg[index].homogeneous, body.meshScale)
            keys[display.getViewerNodeName(body, pin.GeometryType.VISUAL)].set_transform(placement)
        for side in SIDES:
            _arrow_key(keys[f"forces/{side}"], motion.contact_point[side][frame], motion.contact_force[side][frame])
        zmp = motion.zmp[frame]
        keys["zmp"].set_transform(_translation([0.0 if np.isnan(zmp) else zmp, FRONT, 0.0]))
        keys["zmp"].set_property("scale", "vector3", [HIDDEN if np.isnan(zmp) else 1.0] * 3)
    return animation


def _arrow_key(keys: AnimationFrameVisualizer, point: np.ndarray, force: np.ndarray) -> None:
    """Keyframe of an arrow at ``point`` (x, z) along ``force`` (fx, fz), its length ``FORCE_SCALE |force|``."""
    magnitude = float(np.hypot(*force))
    dx, dz = force / magnitude if magnitude > 0.0 else (0.0, 1.0)
    transform = np.eye(4)
    transform[:3, :3] = [[dz, dx, 0.0], [0.0, 0.0, -1.0], [-dx, dz, 0.0]]  # turns +y onto (dx, 0, dz)
    transform[:3, 3] = [point[0], FRONT, point[1]]
    keys.set_transform(transform)
    length = FORCE_SCALE * magnitude
    keys.set_property("scale", "vector3", [1.0, length, 1.0] if length > HIDDEN else [HIDDEN] * 3)


def _translation(xyz: list[float]) -> np.ndarray:
    transform = np.eye(4)
    transform[:3, 3] = xyz
    return transform
