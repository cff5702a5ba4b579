"""`biped-gaits reduce`: small synthetic humanoids reduced to planar bipeds, and Talos regenerated."""

import math
import subprocess
import sys
import tomllib
import warnings
from importlib import resources
from pathlib import Path

import pytest
import trimesh

from biped_gaits import load_robot
from biped_gaits.cli import main
from biped_gaits.errors import ReductionError, RobotDescriptionWarning
from biped_gaits.reduction.files import mapping_text, parameters_table
from biped_gaits.reduction.pipeline import command_line, reduce, reduced
from biped_gaits.reduction.source import resolve_source
from biped_gaits.robot.planar_urdf import sidecar_text, urdf_text

DOCS = Path(__file__).parents[1] / "docs"
TOE, HEEL, HEIGHT = 0.15, -0.05, 0.05
"""The synthetic foot's sole from the ankle, m: every geometry below puts it there."""
BOX = '<box size="0.2 0.1 0.04"/>', "0.05 0 -0.03", "0 0 0"
"""A box 0.2 m long, its bottom 0.05 m below the ankle, from x = −0.05 to 0.15 m: (geometry, xyz, rpy)."""
LIMIT = '<limit lower="-1.5" upper="1.5" effort="100" velocity="6"/>'


def inertial(mass: float, com: str = "0 0 0", inertia: float = 0.01) -> str:
    return (f'<inertial><origin xyz="{com}" rpy="0 0 0"/><mass value="{mass}"/><inertia ixx="{inertia}" ixy="0" '
            f'ixz="0" iyy="{inertia}" iyz="0" izz="{inertia}"/></inertial>')


def joint(name: str, parent: str, child: str, xyz: str = "0 0 0", axis: str | None = "0 1 0",
          limit: str = LIMIT, rpy: str = "0 0 0") -> str:
    moving = f'<axis xyz="{axis}"/>{limit}' if axis else ""
    return (f'<joint name="{name}" type="{"revolute" if axis else "fixed"}"><parent link="{parent}"/>'
            f'<child link="{child}"/><origin xyz="{xyz}" rpy="{rpy}"/>{moving}</joint>\n')


def shapes(kind: str, shapes_: list[tuple[str, str, str]]) -> str:
    return "".join(f'<{kind}><origin xyz="{xyz}" rpy="{rpy}"/><geometry>{geometry}</geometry></{kind}>'
                   for geometry, xyz, rpy in shapes_)


def leg(side: str, foot: str, femur_mass: float = 3.0, knee: str = '<limit lower="0" upper="2.4" effort="150" '
        'velocity="7"/>') -> str:
    """A leg with hip yaw, hip pitch, knee, ankle pitch and ankle roll; thigh 0.3 m, shank 0.35 m."""
    s, y = side[0], 0.08 if side == "left" else -0.08
    return (f'<link name="{s}_hip_yaw">{inertial(0.5)}</link><link name="{s}_thigh">'
            f'{inertial(femur_mass, "0 0 -0.12", 0.03)}</link>'
            f'<link name="{s}_shin">{inertial(2.0, "0 0 -0.15", 0.02)}</link>'
            f'<link name="{s}_ankle">{inertial(0.2)}</link><link name="{s}_foot">{inertial(0.8, "0.04 0 -0.03")}'
            f"{foot}</link>"
            + joint(f"{s}_hip_yaw", "pelvis", f"{s}_hip_yaw", f"0 {y} -0.05", "0 0 1")
            + joint(f"{s}_hip_pitch", f"{s}_hip_yaw", f"{s}_thigh")
            + joint(f"{s}_knee", f"{s}_thigh", f"{s}_shin", "0 0 -0.3", limit=knee)
            + joint(f"{s}_ankle_pitch", f"{s}_shin", f"{s}_ankle", "0 0 -0.35")
            + joint(f"{s}_ankle_roll", f"{s}_ankle", f"{s}_foot", axis="1 0 0"))


def humanoid(foot: str = shapes("collision", [BOX]), right: str | None = None, turned: bool = False) -> str:
    """A 24 kg humanoid: pelvis, a chest on a fixed joint that rolls and yaws, a massless gaze frame, an arm on a
    revolute joint, two legs; ``turned``: all of it below a root turned 180° about z (facing −x)."""
    body = (f'<link name="pelvis">{inertial(6.0, "0 0 0.05", 0.1)}</link>'
            f'<link name="chest">{inertial(4.0, "0 0 0.2", 0.1)}</link>'
            f'<link name="gaze"><inertial><mass value="0"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" '
            'izz="0"/></inertial></link>'
            f'<link name="arm">{inertial(1.0, "0 0 -0.2")}</link>'
            + joint("waist", "pelvis", "chest", "0 0 0.1", axis=None, rpy="0.1 0 0.2")
            + joint("gaze_joint", "chest", "gaze", "0.1 0 0.4", axis=None, rpy="0 0.3 1.2")
            + joint("shoulder", "chest", "arm", "0 0.2 0.3", axis="1 0 0")
            + leg("left", foot) + (right if right is not None else leg("right", foot)))
    if turned:
        body = '<link name="base"/>' + joint("turn", "base", "pelvis", axis=None, rpy="0 0 3.141592653589793") + body
    return f'<?xml version="1.0"?>\n<robot name="Homemade">\n{body}</robot>\n'


def written(tmp_path: Path, text: str, name: str = "homemade") -> Path:
    path = tmp_path / f"{name}.urdf"
    path.write_text(text)
    return path


def quiet_reduction(path: Path, **options):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        return reduced(resolve_source(path), **options)


def sole_of(reduction) -> tuple[float, float, float]:
    return reduction.biped.toe[0], reduction.biped.heel[0], -reduction.biped.toe[1]


# --- what it finds ------------------------------------------------------------------------------------------------

def test_legs_joints_and_segments_of_a_humanoid(tmp_path):
    reduction = quiet_reduction(written(tmp_path, humanoid()))
    biped = reduction.biped
    assert biped.name == "homemade_sagittal"
    assert [j.source for j in reduction.joints] == ["l_hip_pitch", "l_knee", "l_ankle_pitch", "r_hip_pitch", "r_knee",
                                                    "r_ankle_pitch"]
    assert (biped.thigh, biped.shank) == pytest.approx((0.3, 0.35))
    assert biped.mass == pytest.approx(6 + 4 + 1 + 2 * (0.5 + 3 + 2 + 0.2 + 0.8))  # every link, the gaze's 0 too
    assert biped.bodies["torso"].mass == pytest.approx(6 + 4 + 1 + 2 * 0.5)  # pelvis, chest, arm, hip yaw links
    assert biped.bodies["foot"].mass == pytest.approx(1.0)  # ankle pitch and roll links
    assert biped.bodies["femur"].com_z == pytest.approx(-0.12)
    assert biped.hip_half_width == pytest.approx(0.08)
    assert reduction.locked == 1 + 2 * 2  # the shoulder, then hip yaw and ankle roll of each leg
    assert "+x" in reduction.forward


def test_legs_and_joints_given_by_name_give_the_same_biped_and_a_wrong_joint_is_named(tmp_path):
    path = written(tmp_path, humanoid())
    joints = ["l_hip_pitch", "l_knee", "l_ankle_pitch", "r_hip_pitch", "r_knee", "r_ankle_pitch"]
    given = quiet_reduction(path, legs=["l_foot", "r_foot"], joints=joints)
    assert given.biped == quiet_reduction(path).biped
    with pytest.raises(ReductionError, match="'l_hip_yaw' .hip. is not a joint about the lateral axis y"):
        reduced(resolve_source(path), joints=["l_hip_yaw", *joints[1:]])


def test_a_urdf_turned_180_degrees_about_z_is_detected_and_reduces_to_the_same_biped(tmp_path):
    straight = quiet_reduction(written(tmp_path, humanoid()))
    turned = quiet_reduction(written(tmp_path, humanoid(turned=True), "turned"))
    assert turned.forward.startswith("-x of the root link (the root's +x points backward)")
    assert [j.source for j in turned.joints] == [j.source for j in straight.joints]  # left is still l_
    assert [j.sign for j in turned.joints] == [1.0] * 6  # each axis turned with the lateral axis it is measured on
    for segment in ("torso", "femur", "tibia", "foot"):
        a, b = straight.biped.bodies[segment], turned.biped.bodies[segment]
        assert (b.mass, b.com_x, b.com_z, b.inertia) == pytest.approx((a.mass, a.com_x, a.com_z, a.inertia), abs=1e-12)
    assert sole_of(turned) == pytest.approx(sole_of(straight))
    assert turned.biped.limits == straight.biped.limits


def test_a_knee_that_bends_forward_with_a_foot_that_points_forward_is_refused(tmp_path):
    knee = '<limit lower="-2.4" upper="0" effort="150" velocity="7"/>'
    text = humanoid(right=leg("right", shapes("collision", [BOX]), knee=knee))
    text = text.replace('<limit lower="0" upper="2.4" effort="150" velocity="7"/>', knee)
    with pytest.raises(ReductionError, match="knee bends the wrong way.*toe behind the heel"):
        reduced(resolve_source(written(tmp_path, text)))


def test_forward_given_against_the_knees_says_which_to_give(tmp_path):
    with pytest.raises(ReductionError, match=r"--forward -x: the knees bend the wrong way.*give --forward \+x"):
        reduced(resolve_source(written(tmp_path, humanoid())), forward="-x")


def test_asymmetric_legs_warn_with_both_values_and_the_limit_used(tmp_path):
    knee = '<limit lower="0" upper="2.0" effort="120" velocity="7"/>'
    text = humanoid(right=leg("right", shapes("collision", [BOX]), femur_mass=3.5, knee=knee))
    with pytest.warns(RobotDescriptionWarning) as caught:
        reduction = reduced(resolve_source(written(tmp_path, text)))
    message = str(caught[0].message)
    assert "femur mass: left 3 kg, right 3.5 kg" in message
    assert "knee limits: left 0..2.4 rad, 150 N m, 7 rad/s, right 0..2 rad, 120 N m, 7 rad/s, using 0..2 rad, " \
           "120 N m, 7 rad/s" in message
    assert reduction.biped.bodies["femur"].mass == pytest.approx(3.25)
    assert (reduction.biped.limits["knee"].upper, reduction.biped.limits["knee"].effort) == (2.0, 120.0)


# --- soles from every geometry -------------------------------------------------------------------------------------

def test_sole_from_spheres(tmp_path):
    spheres = [('<sphere radius="0.01"/>', f"{x} {y} -0.04", "0 0 0") for x in (0.15, -0.05) for y in (0.03, -0.03)]
    reduction = quiet_reduction(written(tmp_path, humanoid(shapes("collision", spheres))))
    assert sole_of(reduction) == pytest.approx((TOE, HEEL, HEIGHT))
    assert reduction.soles["left"].source == "collision spheres of l_foot"


def test_sole_from_a_cylinder_lying_along_x(tmp_path):
    cylinder = ('<cylinder radius="0.02" length="0.2"/>', "0.05 0 -0.03", f"0 {math.pi / 2} 0")
    reduction = quiet_reduction(written(tmp_path, humanoid(shapes("collision", [cylinder]))))
    assert sole_of(reduction) == pytest.approx((TOE, HEEL, HEIGHT))


def test_sole_from_a_box_collision_before_a_visual_mesh(tmp_path):
    foot = shapes("visual", [('<mesh filename="missing.stl"/>', "0 0 0", "0 0 0")]) + shapes("collision", [BOX])
    reduction = quiet_reduction(written(tmp_path, humanoid(foot)))
    assert sole_of(reduction) == pytest.approx((TOE, HEEL, HEIGHT))
    assert reduction.soles["right"].source == "collision box of r_foot"


def y_up_foot() -> trimesh.Trimesh:
    """The foot box modelled y up: 0.04 m tall along y, 0.12 m wide along z (read lying, it would be 0.06 m high)."""
    mesh = trimesh.creation.box(extents=(0.2, 0.04, 0.12))
    mesh.apply_translation((0.05, -0.03, 0.0))
    return mesh


def test_sole_from_a_visual_mesh_whose_up_axis_is_y(tmp_path):
    """An STL modelled y up, stood up by its origin's roll of 90°."""
    y_up_foot().export(tmp_path / "foot.stl")
    foot = shapes("visual", [('<mesh filename="foot.stl"/>', "0 0 0", f"{math.pi / 2} 0 0")])
    reduction = quiet_reduction(written(tmp_path, humanoid(foot)))
    assert sole_of(reduction) == pytest.approx((TOE, HEEL, HEIGHT))
    assert reduction.soles["left"].source == "visual mesh foot.stl of l_foot"


def test_sole_from_a_collada_mesh_written_y_up(tmp_path):
    """The same box in a Collada file whose <up_axis> is Y_UP, placed with no rotation: the file's axes count."""
    text = trimesh.exchange.dae.export_collada(y_up_foot())
    text = text.decode() if isinstance(text, bytes) else text
    assert "<up_axis>Y_UP</up_axis>" in text
    (tmp_path / "foot.dae").write_text(text)
    foot = shapes("collision", [('<mesh filename="foot.dae" scale="1 1 1"/>', "0 0 0", "0 0 0")])
    reduction = quiet_reduction(written(tmp_path, humanoid(foot)))
    assert sole_of(reduction) == pytest.approx((TOE, HEEL, HEIGHT))


def test_no_foot_geometry_asks_for_the_sole_and_the_sole_option_reduces(tmp_path):
    path = written(tmp_path, humanoid(foot=""))
    with pytest.raises(ReductionError, match="no box, sphere, cylinder or readable mesh.*--sole HEEL_X:TOE_X:HEIGHT"):
        reduced(resolve_source(path))
    reduction = quiet_reduction(path, sole=(-0.06, 0.14, 0.07))
    assert sole_of(reduction) == pytest.approx((0.14, -0.06, 0.07))
    assert reduction.soles["left"].source == "--sole option"


# --- the files, the command, the loader ----------------------------------------------------------------------------

def test_reduce_writes_a_urdf_that_loads_with_the_same_parameters(tmp_path):
    reduction = reduce(written(tmp_path, humanoid()), tmp_path / "out", posture={"shoulder": 0.3})
    urdf, sidecar = reduction.files
    assert (urdf.name, sidecar.name) == ("homemade_sagittal.urdf", "homemade_sagittal.toml")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        robot = load_robot(urdf)
    assert robot.mass == pytest.approx(reduction.biped.mass)
    assert robot.leg_length == pytest.approx(0.3 + 0.35 + HEIGHT)
    record = tomllib.loads(sidecar.read_text())["reduction"]
    assert record["joints"]["left_knee"] == {"source": "l_knee", "sign": 1, "offset": 0.0}
    assert record["posture"] == {"shoulder": 0.3}


def test_command_line_reduces_and_bad_input_writes_nothing(tmp_path, capsys):
    source = written(tmp_path, humanoid())
    assert main(["reduce", str(source), "--out", str(tmp_path / "a")]) == 0
    out = capsys.readouterr().out
    assert "forward: +x of the root link" in out and "left sole: toe +0.1500 m, heel -0.0500 m" in out
    assert main(["reduce", str(source), "--out", str(tmp_path / "b"), "--sole", "0.1:-0.1:0.05"]) == 2
    assert "give HEEL_X:TOE_X:HEIGHT" in capsys.readouterr().err
    assert not (tmp_path / "b").exists()


def test_python_m_biped_gaits_cli_reduce_help():
    run = subprocess.run([sys.executable, "-m", "biped_gaits.cli", "reduce", "--help"], capture_output=True,
                         text=True, check=False)
    assert run.returncode == 0
    assert "--sole HEEL_X:TOE_X:HEIGHT" in run.stdout


def test_fixed_joints_that_roll_and_yaw_and_a_massless_link_load(tmp_path):
    """The planar table3 with a camera mount (fixed, rolled and yawed) and a massless sensor frame on it."""
    text = (resources.files("biped_gaits.urdf") / "table3.urdf").read_text()
    extra = (f'<link name="camera">{inertial(0.5)}</link><link name="gaze"><inertial><mass value="0"/><inertia '
             'ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>'
             + joint("camera_mount", "torso", "camera", "0.1 0 0.5", axis=None, rpy="0.4 0.1 1.2")
             + joint("gaze_joint", "camera", "gaze", "0 0 0.05", axis=None, rpy="1.0 0 0.5"))
    path = tmp_path / "table3_camera.urdf"
    path.write_text(text.replace("</robot>", extra + "</robot>"))
    assert load_robot(path).mass == pytest.approx(load_robot("table3").mass + 0.5)


def test_a_massless_root_with_its_mass_on_a_fixed_link_loads(tmp_path):
    text = (resources.files("biped_gaits.urdf") / "table3.urdf").read_text()
    text = text.replace('<mass value="44"/>\n      <inertia ixx="2.53" ixy="0" ixz="0" iyy="2.53" iyz="0" izz="2.53"/>',
                        '<mass value="0"/>\n      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>', 1)
    trunk = f'<link name="trunk">{inertial(44.0, "0 0 0.31", 2.53)}</link>' + joint("trunk_joint", "torso", "trunk",
                                                                                      axis=None)
    path = tmp_path / "table3_trunk.urdf"
    path.write_text(text.replace("</robot>", trunk + "</robot>"))
    assert load_robot(path).mass == pytest.approx(load_robot("table3").mass)


def test_a_revolute_joint_below_a_yawed_fixed_joint_is_not_planar(tmp_path):
    text = (resources.files("biped_gaits.urdf") / "table3.urdf").read_text()
    extra = (f'<link name="mount">{inertial(0.5)}</link><link name="arm">{inertial(0.5)}</link>'
             + joint("mount_joint", "torso", "mount", "0 0 0.5", axis=None, rpy="0 0 0.7")
             + joint("arm_joint", "mount", "arm"))
    path = tmp_path / "table3_arm.urdf"
    path.write_text(text.replace("</robot>", extra + "</robot>"))
    with pytest.raises(Exception, match="arm_joint.*fixed joints above it turn its axis|moving chains"):
        load_robot(path)


# --- Talos, shipped ------------------------------------------------------------------------------------------------

TALOS = "talos_full_v2_box"
TALOS_COMMAND = command_line(TALOS, "urdf", None, None, None, None, None, None)


@pytest.fixture(scope="module")
def talos():
    return reduced(resolve_source(TALOS), command=TALOS_COMMAND)


def test_committed_talos_sagittal_is_what_the_command_writes(talos):
    shipped = resources.files("biped_gaits.urdf")
    assert (shipped / "talos_sagittal.urdf").read_text() == urdf_text(talos.biped)
    assert (shipped / "talos_sagittal.toml").read_text() == sidecar_text(talos.biped) + mapping_text(talos)


def test_talos_reduction_keeps_the_mass_and_the_pitch_limits(talos):
    biped = talos.biped
    assert biped.mass == pytest.approx(93.335724, abs=1e-6)  # the sum of every link of talos_full_v2_box.urdf
    assert not talos.differences
    assert (biped.thigh, biped.shank, *biped.toe, *biped.heel) == pytest.approx((0.38, 0.325, 0.105, -0.11, -0.105,
                                                                                 -0.11))
    assert [biped.limits[r].effort for r in ("hip", "knee", "ankle")] == [160.0, 300.0, 160.0]
    assert talos.soles["left"].source == "collision box of leg_left_6_link"


def test_docs_table_is_talos_reduction(talos):
    assert parameters_table(talos.biped) in (DOCS / "your_own_biped.md").read_text()


def test_robots_shows_the_parameters_of_any_urdf(tmp_path, capsys):
    urdf = reduce(written(tmp_path, humanoid()), tmp_path / "out").files[0]
    assert main(["robots", str(urdf), "table3"]) == 0
    rows = capsys.readouterr().out.splitlines()
    assert rows[2].split()[:3] == ["homemade_sagittal", "24.00", "0.70"]  # name, mass kg, leg m (0.3 + 0.35 + 0.05)
    assert rows[3].split()[0] == "table3"


def test_the_pages_humanoid_example_runs(tmp_path, monkeypatch):
    """The Python block of docs/your_own_biped.md that reduces Romeo, run as written in a scratch folder."""
    page = (DOCS / "your_own_biped.md").read_text()
    (block,) = [b.split("```", 1)[0] for b in page.split("```python\n")[1:] if 'reduce("romeo"' in b]
    monkeypatch.chdir(tmp_path)
    namespace: dict = {}
    exec(compile(block, "docs/your_own_biped.md", "exec"), namespace)
    assert namespace["robot"].name == "romeo_sagittal" and (tmp_path / "robots" / "romeo_sagittal.toml").is_file()


def test_simple_humanoid_of_example_robot_data_is_asked_for_its_sole():
    with pytest.raises(ReductionError, match="LLEG_ANKLE_P .*no box, sphere, cylinder or readable mesh.*--sole"):
        reduced(resolve_source("simple_humanoid"))
