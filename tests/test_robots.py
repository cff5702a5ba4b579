"""The shipped robots, the URDF generator and the validation of a URDF."""

import importlib.metadata
import math
import re
import subprocess
import sys
from importlib import resources
from pathlib import Path

import pytest

from biped_gaits import (
    FrameNotFound,
    InvalidInertia,
    NonPlanarJoint,
    NotABiped,
    RobotDescriptionError,
    UnknownRobot,
    load_robot,
    shipped_robots,
)
from biped_gaits.robot.paper_robots import PAPER_ROBOTS, planar
from biped_gaits.robot.planar_urdf import sidecar_text, urdf_text


def shipped_text(name: str) -> str:
    return (resources.files("biped_gaits.urdf") / name).read_text()


def test_shipped_robots_are_the_papers_three_and_talos_reduced():
    assert shipped_robots() == ["phema", "rabbit", "table3", "talos_sagittal"]


@pytest.mark.parametrize("name", sorted(PAPER_ROBOTS))
def test_committed_urdfs_are_what_the_generator_writes(name):
    robot = PAPER_ROBOTS[name]
    assert shipped_text(f"{name}.urdf") == urdf_text(planar(robot))
    assert shipped_text(f"{name}.toml") == sidecar_text(planar(robot))


def test_limits_and_armature_reach_the_model(rabbit):
    assert list(rabbit.torque_limit) == [150.0] * 6
    assert list(rabbit.velocity_limit) == [8.4, 8.4, 4.2] * 2
    assert list(rabbit.armature) == [0.83, 0.83, 0.0] * 2
    assert rabbit.friction == pytest.approx(2 / 3)
    assert rabbit.lower[1] == float(f"{math.radians(6.0):.6g}")  # the knee bends one way, never straight (6 digits)


def test_foot_geometry_and_leg_length(table3):
    leg = table3.legs["left"]
    assert (leg.ankle_height, leg.toe_length, leg.heel_length) == pytest.approx((0.1, 0.12, 0.09))
    assert table3.leg_length == pytest.approx(0.7)


def test_leg_exchange_swaps_legs_and_shifts_back(table3):
    q = [1.0, 0.7, 0.1, 1, 2, 3, 4, 5, 6]
    assert list(table3.exchange(q, shift=0.4)) == pytest.approx([0.6, 0.7, 0.1, 4, 5, 6, 1, 2, 3])


def write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "robot.urdf"
    path.write_text(text)
    return path


def test_unknown_robot_lists_the_shipped_ones():
    with pytest.raises(UnknownRobot, match="table3"):
        load_robot("asimo")


def test_missing_file(tmp_path):
    with pytest.raises(RobotDescriptionError, match="no URDF file"):
        load_robot(tmp_path / "nothing.urdf")


@pytest.mark.parametrize("length", [500, 3000])
def test_a_truncated_urdf_is_one_message_naming_the_line(tmp_path, capfd, length):
    text = shipped_text("table3.urdf")[:length]
    with pytest.raises(RobotDescriptionError, match=r"not well-formed XML at line (\d+), column \d+") as error:
        load_robot(write(tmp_path, text))
    line = int(re.search(r"at line (\d+)", str(error.value)).group(1))
    assert 1 < line <= text.count("\n") + 1
    assert capfd.readouterr() == ("", "")  # no parser's lines of its own


def test_an_xml_file_that_is_no_urdf(tmp_path):
    with pytest.raises(RobotDescriptionError, match="the root element is <sdf>, not <robot>"):
        load_robot(write(tmp_path, '<?xml version="1.0"?>\n<sdf version="1.6"/>\n'))


def example_robot(suffix: str) -> Path:
    """A URDF of the installed example-robot-data, by the end of its path."""
    distribution = importlib.metadata.distribution("example-robot-data")
    return next(Path(str(distribution.locate_file(f))) for f in distribution.files or [] if str(f).endswith(suffix))


@pytest.mark.parametrize(("suffix", "chains"), [("ur_description/urdf/ur5_robot.urdf", "1 moving chain "),
                                                ("solo_description/robots/solo.urdf", "4 moving chains"),
                                                ("anymal_b_simple_description/robots/anymal.urdf", "4 moving chains")])
def test_a_robot_that_is_no_biped_is_told_so_first(suffix, chains):
    """Before its root link's name (and whatever the torso is mapped to): the shape of its tree."""
    for names in (None, {"torso": "base_link"}):
        with pytest.raises(NotABiped, match=f"^this URDF is not a planar biped: found {chains}"):
            load_robot(example_robot(suffix), names=names)


def test_a_biped_with_another_root_name_is_told_to_map_it(tmp_path):
    text = shipped_text("table3.urdf").replace('"torso"', '"pelvis"')
    with pytest.raises(RobotDescriptionError,
                       match=r"the root link is 'pelvis', expected 'torso'.*Map the role.*robot.toml.*\[names\]"):
        load_robot(write(tmp_path, text))


def test_non_planar_axis(tmp_path):
    text = shipped_text("table3.urdf").replace('<axis xyz="0 1 0"/>', '<axis xyz="1 0 0"/>', 1)
    with pytest.raises(NonPlanarJoint, match="left_hip.*turn|left_hip.*axis"):
        load_robot(write(tmp_path, text))


def test_joint_origin_with_roll(tmp_path):
    text = shipped_text("table3.urdf").replace('rpy="0 0 0"/>\n    <axis', 'rpy="0.3 0 0"/>\n    <axis', 1)
    with pytest.raises(NonPlanarJoint, match="roll or yaw"):
        load_robot(write(tmp_path, text))


def test_missing_toe_frame_lists_the_frames(tmp_path):
    text = shipped_text("table3.urdf").replace("right_toe", "right_tip")
    with pytest.raises(FrameNotFound, match=r"right_toe.*right_tip") as error:
        load_robot(write(tmp_path, text))
    assert "right_tip" in error.value.available


def test_non_positive_mass(tmp_path):
    text = re.sub(r'<mass value="44"/>', '<mass value="-1"/>', shipped_text("table3.urdf"))
    with pytest.raises(InvalidInertia, match="torso.*not positive"):
        load_robot(write(tmp_path, text))


def test_inertia_not_positive_definite(tmp_path):
    text = shipped_text("table3.urdf").replace('ixx="2.53"', 'ixx="-2.53"')
    with pytest.raises(InvalidInertia, match="eigenvalues"):
        load_robot(write(tmp_path, text))


def test_a_renamed_urdf_loads_through_a_mapping(tmp_path):
    text = shipped_text("table3.urdf").replace("left_knee", "l_knee_pitch")
    robot = load_robot(write(tmp_path, text), names={"left_knee": "l_knee_pitch"})
    assert robot.joint_names[1] == "l_knee_pitch"


def test_cli_robots_table():
    out = subprocess.run([sys.executable, "-m", "biped_gaits.cli", "robots"], capture_output=True, text=True,
                         check=True).stdout
    assert re.search(r"table3\s.*56\.0", out) and re.search(r"rabbit\s.*39\.0", out)
    header, rule, *lines = out.splitlines()
    rows = lines[:len(shipped_robots())]
    assert [row.split()[0] for row in rows] == shipped_robots()

    def cells(line: str) -> list[tuple[int, int]]:  # (start, end) of the cells, apart by two spaces or more
        return [match.span() for match in re.finditer(r"\S+(?: \S+)*", line)]

    # Every row's cells end where the header's do (the first column starts where the header's does).
    for row in rows:
        assert len(cells(row)) == len(cells(header))
        assert cells(row)[0][0] == 0 and [end for _, end in cells(row)[1:]] == [end for _, end in cells(header)[1:]]
    assert len(rule) == len(header) and set(rule) == {"-"}
    legend = "\n".join(lines[len(rows):])
    for symbol, meaning in (("h_p", "ankle's height"), ("l_d", "ankle-to-toe"), ("l_g", "heel-to-ankle")):
        assert re.search(f"{symbol}[^,]*{meaning}", legend), symbol


def test_cli_robots_help_describes_the_command():
    out = subprocess.run([sys.executable, "-m", "biped_gaits.cli", "robots", "--help"], capture_output=True,
                         text=True, check=True).stdout
    assert "List the shipped robots" in out and "h_p/l_d/l_g" in out


def test_cli_bad_robot_is_one_line_and_non_zero(tmp_path):
    run = subprocess.run([sys.executable, "-m", "biped_gaits.cli", "optimize", "--robot", "asimo"],
                         capture_output=True, text=True)
    assert run.returncode != 0
    assert "unknown robot 'asimo'" in run.stderr and "Traceback" not in run.stderr
