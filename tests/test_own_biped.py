"""Bring your own biped: a planar URDF with its own names and proportions, its validation, and Talos reduced."""

import math
import re
import subprocess
import sys
import warnings
from pathlib import Path

import pytest

from biped_gaits import FrameNotFound, InvalidInertia, NonPlanarJoint, RobotDescriptionError, load_robot
from biped_gaits.cli import main
from biped_gaits.errors import NotABiped, RobotDescriptionWarning
from biped_gaits.options import GaitOptions
from biped_gaits.solve.optimize import FEASIBILITY_TOLERANCE, optimize
from biped_gaits.solve.result import GaitResult
from tests.recheck import assert_rechecked

DATA = Path(__file__).parent / "data"
DOCS = Path(__file__).parents[1] / "docs"
TALOS_SPEED = 0.8
"""The speed of the reduced Talos's reference gaits, m/s."""

LIMIT = '<limit lower="-1.5" upper="1.5" effort="200" velocity="6"/>'
KNEE_LIMIT = '<limit lower="0" upper="2.4" effort="200" velocity="6"/>'
FOOT_BOX = ('<collision><origin xyz="0.04 0 -0.04" rpy="0 0 0"/><geometry><box size="0.2 0.08 0.08"/></geometry>'
            "</collision>")
NAMES = {"torso": "pelvis", "left_hip": "l_hip_pitch", "left_knee": "l_knee_pitch", "left_ankle": "l_ankle_pitch",
         "left_foot": "l_foot", "right_hip": "r_hip_pitch", "right_knee": "r_knee_pitch",
         "right_ankle": "r_ankle_pitch", "right_foot": "r_foot"}
SIDECAR = "friction = 0.7\n[names]\n" + "".join(f'{role} = "{name}"\n' for role, name in NAMES.items())


def link(name: str, mass: float = 1.0, inertia: float = 0.01, com: tuple[float, float] = (0.0, 0.0),
         extra: str = "") -> str:
    return (f'<link name="{name}"><inertial><origin xyz="{com[0]} 0 {com[1]}" rpy="0 0 0"/><mass value="{mass}"/>'
            f'<inertia ixx="{inertia}" ixy="0" ixz="0" iyy="{inertia}" iyz="0" izz="{inertia}"/></inertial>{extra}'
            "</link>\n")


def joint(name: str, parent: str, child: str, z: float = 0.0, kind: str = "revolute", limit: str = LIMIT,
          axis: str = "0 1 0", rpy: str = "0 0 0", y: float = 0.0) -> str:
    body = f'<axis xyz="{axis}"/>{limit}' if kind != "fixed" else ""
    return (f'<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>'
            f'<origin xyz="0 {y} {z}" rpy="{rpy}"/>{body}</joint>\n')


def leg(side: str, thigh: float = 0.32, shank: float = 0.36, femur_mass: float = 2.5, foot: str = FOOT_BOX) -> str:
    """One leg: thigh and shank lengths (m), foot box 0.2 x 0.08 m with the ankle 0.14 m behind its toe."""
    s = side[0]
    y = 0.06 if s == "l" else -0.06
    return (link(f"{s}_thigh", femur_mass, 0.03, (0.0, -0.14)) + link(f"{s}_shin", 3.0, 0.04, (0.0, -0.16))
            + link(f"{s}_foot", 1.2, 0.006, (0.03, -0.04), foot)
            + joint(f"{s}_hip_pitch", "pelvis", f"{s}_thigh", y=y)
            + joint(f"{s}_knee_pitch", f"{s}_thigh", f"{s}_shin", -thigh, limit=KNEE_LIMIT)
            + joint(f"{s}_ankle_pitch", f"{s}_shin", f"{s}_foot", -shank))


def biped(left: str | None = None, right: str | None = None, extra: str = "") -> str:
    """A planar biped of 46.4 kg with other names and proportions than the shipped robots."""
    return ('<?xml version="1.0"?>\n<robot name="strider">\n' + link("pelvis", 33.0, 1.6, (0.02, 0.25))
            + (left if left is not None else leg("left")) + (right if right is not None else leg("right"))
            + extra + "</robot>\n")


def write(tmp_path: Path, text: str, sidecar: str | None = SIDECAR, name: str = "strider") -> Path:
    path = tmp_path / f"{name}.urdf"
    path.write_text(text)
    if sidecar is not None:
        path.with_suffix(".toml").write_text(sidecar)
    return path


def load_quietly(path: Path, **kwargs):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        return load_robot(path, **kwargs)


# --- loading through a mapping, sole points from the foot box --------------------------------------------------

def test_names_from_the_sidecar_and_sole_points_from_the_foot_box(tmp_path):
    robot = load_quietly(write(tmp_path, biped()))
    assert robot.joint_names == ["l_hip_pitch", "l_knee_pitch", "l_ankle_pitch",
                                 "r_hip_pitch", "r_knee_pitch", "r_ankle_pitch"]
    leg = robot.legs["left"]
    assert (leg.ankle_height, leg.toe_length, leg.heel_length) == pytest.approx((0.08, 0.14, 0.06))
    assert robot.model.frames[leg.toe_frame].name == "left_toe"
    assert robot.leg_length == pytest.approx(0.32 + 0.36 + 0.08)
    assert robot.friction == 0.7


def test_names_argument_overrides_the_sidecar(tmp_path):
    text = biped().replace("l_knee_pitch", "l_knee_y")
    robot = load_quietly(write(tmp_path, text), names={"left_knee": "l_knee_y"})
    assert robot.joint_names[1] == "l_knee_y"


def test_unknown_role_in_the_mapping(tmp_path):
    with pytest.raises(RobotDescriptionError, match="unknown role.*left_elbow"):
        load_robot(write(tmp_path, biped()), names={"left_elbow": "x"})


def test_mapped_joint_that_does_not_exist(tmp_path):
    with pytest.raises(FrameNotFound, match="l_knee.*left knee joint"):
        load_robot(write(tmp_path, biped()), names={"left_knee": "l_knee"})


def test_mapping_in_the_wrong_order(tmp_path):
    with pytest.raises(RobotDescriptionError, match="in this order"):
        load_robot(write(tmp_path, biped()), names={"left_knee": "l_ankle_pitch", "left_ankle": "l_knee_pitch"})


# --- the tree: a torso and two legs of three revolute joints ----------------------------------------------------

def test_leg_with_two_joints(tmp_path):
    short = leg("left").replace('"l_knee_pitch" type="revolute"', '"l_knee_pitch" type="fixed"')
    with pytest.raises(NotABiped, match=r"l_hip_pitch' has 2 moving joints.*exactly three"):
        load_robot(write(tmp_path, biped(left=short)))


def test_leg_with_four_joints(tmp_path):
    toe = link("l_toe_segment", 0.2, 0.001) + joint("l_toe_pitch", "l_foot", "l_toe_segment", -0.08)
    with pytest.raises(NotABiped, match=r"has 4 moving joints \(l_hip_pitch, l_knee_pitch, l_ankle_pitch, l_toe_pitch"):
        load_robot(write(tmp_path, biped(extra=toe)))


def test_branch_in_a_leg(tmp_path):
    spur = link("l_spur", 0.2, 0.001) + joint("l_spur_pitch", "l_thigh", "l_spur", -0.1)
    with pytest.raises(NotABiped, match="branches at link 'l_thigh'"):
        load_robot(write(tmp_path, biped(extra=spur)))


def test_an_arm_is_a_third_chain(tmp_path):
    arm = link("arm", 2.0, 0.02) + joint("shoulder", "pelvis", "arm", 0.5)
    with pytest.raises(NotABiped, match="not a planar biped: found 3 moving chains from link 'pelvis'.*shoulder"):
        load_robot(write(tmp_path, biped(extra=arm)))


def test_a_fixed_arm_is_lumped_into_the_torso(tmp_path):
    arm = link("arm", 2.0, 0.02) + joint("shoulder", "pelvis", "arm", 0.5, kind="fixed")
    assert load_quietly(write(tmp_path, biped(extra=arm))).mass == pytest.approx(48.4)


# --- planarity --------------------------------------------------------------------------------------------------

def test_joint_axis_not_along_y(tmp_path):
    text = biped().replace('<axis xyz="0 1 0"/>' + KNEE_LIMIT, '<axis xyz="0 0 1"/>' + KNEE_LIMIT, 1)
    with pytest.raises(NonPlanarJoint, match="l_knee_pitch.*axis"):
        load_robot(write(tmp_path, text))


def test_joint_origin_that_rolls_the_leg_out_of_the_plane(tmp_path):
    text = biped().replace('xyz="0 0.06 0.0" rpy="0 0 0"', 'xyz="0 0.06 0.0" rpy="0.2 0 0"')
    with pytest.raises(NonPlanarJoint, match="l_hip_pitch.*roll or yaw"):
        load_robot(write(tmp_path, text))


# --- masses and inertias ----------------------------------------------------------------------------------------

def test_non_positive_mass(tmp_path):
    with pytest.raises(InvalidInertia, match="r_shin.*mass 0.0 kg is not positive"):
        load_robot(write(tmp_path, biped(right=leg("right").replace('<mass value="3.0"/>', '<mass value="0"/>'))))


def test_inertia_not_positive_definite(tmp_path):
    bad = leg("right").replace('ixx="0.04" ixy="0"', 'ixx="0.04" ixy="0.5"')
    with pytest.raises(InvalidInertia, match="r_shin.*eigenvalues"):
        load_robot(write(tmp_path, biped(right=bad)))


# --- identical legs ---------------------------------------------------------------------------------------------

def test_legs_of_different_lengths_warn_and_say_which(tmp_path):
    with pytest.warns(UserWarning, match=r"legs differ in thigh length \(m\): left \[0.32\], right \[0.3\]"):
        load_robot(write(tmp_path, biped(right=leg("right", thigh=0.30))))


def test_legs_of_different_masses_warn_and_say_which(tmp_path):
    with pytest.warns(UserWarning, match=r"legs differ in femur mass \(kg\): left \[2.5\], right \[2.7\]"):
        load_robot(write(tmp_path, biped(right=leg("right", femur_mass=2.7))))


def test_legs_of_different_inertias_warn_and_say_which(tmp_path):
    heavy = leg("right").replace('iyy="0.04"', 'iyy="0.05"')
    with pytest.warns(UserWarning, match=r"legs differ in tibia inertia \(kg m²\): left \[0.04\], right \[0.05\]"):
        load_robot(write(tmp_path, biped(right=heavy)))


# --- foot points ------------------------------------------------------------------------------------------------

def test_foot_without_box_or_sole_frames(tmp_path):
    with pytest.raises(FrameNotFound, match="left_toe.*<box> collision"):
        load_robot(write(tmp_path, biped(left=leg("left", foot=""))))


def test_a_toe_without_its_heel_is_not_completed_from_the_box(tmp_path):
    toe = link("l_tip") + joint("l_tip_joint", "l_foot", "l_tip", -0.08, kind="fixed")
    with pytest.raises(FrameNotFound, match="no frame 'left_heel'"):
        load_robot(write(tmp_path, biped(extra=toe)), names={"left_toe": "l_tip"})


def test_a_tilted_foot_box_is_not_a_flat_foot(tmp_path):
    tilted = FOOT_BOX.replace('rpy="0 0 0"', 'rpy="0 0.3 0"')
    with pytest.raises(RobotDescriptionError, match="left foot is not flat"):
        load_robot(write(tmp_path, biped(left=leg("left", foot=tilted))))


# --- meshes and limits ------------------------------------------------------------------------------------------

def test_missing_mesh_loads_without_it_and_says_which_file(tmp_path):
    visual = '<visual><geometry><mesh filename="package://strider_description/meshes/shin.stl"/></geometry></visual>'
    text = biped().replace('<link name="l_shin">', '<link name="l_shin">' + visual)
    with pytest.warns(UserWarning, match=r"mesh 'package://strider_description/meshes/shin.stl' of link 'l_shin'"):
        robot = load_robot(write(tmp_path, text))
    assert robot.model.nv == 9


def test_a_mesh_that_exists_is_found_without_a_warning(tmp_path):
    (tmp_path / "meshes").mkdir()
    (tmp_path / "meshes" / "shin.stl").write_text("solid empty\nendsolid empty\n")
    visual = '<visual><geometry><mesh filename="meshes/shin.stl"/></geometry></visual>'
    load_quietly(write(tmp_path, biped().replace('<link name="l_shin">', '<link name="l_shin">' + visual)))


def warned(record: pytest.WarningsRecorder, pattern: str) -> bool:
    return any(re.search(pattern, str(w.message)) for w in record)


def test_absent_limits_are_defaulted_with_one_warning_naming_joints_and_defaults(tmp_path):
    text = biped().replace(KNEE_LIMIT, "").replace('_knee_pitch" type="revolute"', '_knee_pitch" type="continuous"')
    with pytest.warns(RobotDescriptionWarning) as record:
        robot = load_robot(write(tmp_path, text))
    assert len(record) == 1
    assert warned(record, r"knee \(l_knee_pitch, r_knee_pitch\) no effort/velocity/lower/upper limit, using effort "
                          r"139.2 N m, velocity 5 rad/s, lower 0 rad, upper 2.443 rad")
    for knee in ("l_knee_pitch", "r_knee_pitch"):
        index = robot.joint_names.index(knee)
        assert (robot.torque_limit[index], robot.velocity_limit[index]) == pytest.approx((3.0 * robot.mass, 5.0))
        assert (robot.lower[index], robot.upper[index]) == pytest.approx((0.0, math.radians(140.0)))


def test_zero_effort_is_defaulted_with_a_warning(tmp_path):
    text = biped().replace(KNEE_LIMIT, KNEE_LIMIT.replace('effort="200"', 'effort="0"'))
    with pytest.warns(UserWarning) as record:
        robot = load_robot(write(tmp_path, text))
    assert warned(record, r"knee \(l_knee_pitch, r_knee_pitch\) no effort limit, using effort 139.2 N m \(effort: "
                          r"3 N m per kg")
    assert robot.torque_limit[[1, 4]] == pytest.approx([139.2, 139.2])


def test_cli_says_defaulted_limits_once_in_one_line(tmp_path, capsys):
    """check, plot and play load the robot more than once: the warning shows once, one line, no source line."""
    text = biped()
    for limit in (LIMIT, KNEE_LIMIT):
        text = text.replace(limit, "")
    with pytest.warns(RobotDescriptionWarning):
        robot = load_robot(write(tmp_path, text))
    saved = optimize(robot, 1, 0.5, options=GaitOptions(samples=5)).save(tmp_path / "gait.json")
    for command in (["check", str(saved)], ["plot", str(saved), "--out", str(tmp_path / "plots")],
                    ["play", str(saved), "--html", str(tmp_path / "gait.html")]):
        assert main(command) in (0, 1)
        error = capsys.readouterr().err
        lines = [line for line in error.splitlines() if "limit" in line or "Warning" in line]
        assert len(lines) == 1 and lines[0].startswith("biped-gaits: warning: strider.urdf: default limits"), \
            (command, error)
        assert "hip (l_hip_pitch, r_hip_pitch)" in lines[0] and "UserWarning" not in error


def test_a_found_mesh_is_read_from_anywhere(tmp_path):
    """The model's URDF text names a relative mesh by its absolute path (figures and playback read that text)."""
    (tmp_path / "meshes").mkdir()
    (tmp_path / "meshes" / "shin.stl").write_text("solid empty\nendsolid empty\n")
    visual = '<visual><geometry><mesh filename="meshes/shin.stl"/></geometry></visual>'
    robot = load_quietly(write(tmp_path, biped().replace('<link name="l_shin">', '<link name="l_shin">' + visual)))
    assert f'filename="{(tmp_path / "meshes" / "shin.stl").resolve()}"' in robot.description


# --- your own biped walks ---------------------------------------------------------------------------------------

@pytest.mark.parametrize(("gait", "speed"), [(1, 0.5), (4, 1.0)])
def test_own_biped_walks_optimally(tmp_path, gait, speed):
    """On a coarse grid (10 points per phase), with the default solver and starts: about 0.5 s for gait 1, 3 s for
    gait 4."""
    robot = load_quietly(write(tmp_path, biped()))
    result = optimize(robot, gait, speed, options=GaitOptions(samples=10))
    assert result.status == "optimal", result.message
    assert result.violations["grid.speed"] <= FEASIBILITY_TOLERANCE  # |d − v T| / leg length, as optimize measures it
    assert result.step_length / result.duration == pytest.approx(speed, rel=1e-5)
    assert result.robot["joint_names"][0] == "l_hip_pitch"


# --- the reduced Talos's gaits (its reduction: tests/test_reduction.py) --------------------------------------------

@pytest.mark.parametrize("gait", [1, 4])
def test_talos_gait_rechecked_from_its_file(gait):
    path = DATA / f"talos_sagittal_gait{gait}_{TALOS_SPEED:g}.json"
    assert GaitResult.load(path).robot["name"] == "talos_sagittal"
    # d/T on the 210-sample grid is within 1.1e-6 of the speed for the toe-rotation gait (quadrature of ds/ṡ).
    assert_rechecked(path, TALOS_SPEED, speed_tolerance=1e-5)


# --- the page docs/your_own_biped.md and its example -------------------------------------------------------------

def test_the_example_prints_what_the_doc_quotes(tmp_path):
    """examples/your_own_biped.py (a few seconds) prints the mass, status, cost, step and half step the doc quotes."""
    quoted = re.search(r"`python examples/your_own_biped.py` prints, for its ([\d.]+) kg robot: gait 1 at 0.5 m/s "
                       r"(\w+), cost\s+([\d.]+) N² m s, step ([\d.]+) m, half step ([\d.]+) s",
                       (DOCS / "your_own_biped.md").read_text())
    assert quoted, "docs/your_own_biped.md no longer quotes the example's figures in the expected words"
    example = Path(__file__).parents[1] / "examples" / "your_own_biped.py"
    run = subprocess.run([sys.executable, str(example), str(tmp_path)], capture_output=True, text=True, check=True)
    printed = (re.search(r"loaded strider: ([\d.]+) kg", run.stdout).groups()
               + re.search(r"gait 1 at 0.5 m/s: (\w+), cost ([\d.]+) N² m s, step ([\d.]+) m, half step ([\d.]+) s",
                           run.stdout).groups())
    assert printed == quoted.groups()
    assert (tmp_path / "strider_gait1_0.5.json").stat().st_mode & 0o777 == 0o644
