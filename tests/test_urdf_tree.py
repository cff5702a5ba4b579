"""``urdf_tree`` reads a URDF as yourdfpy does: the same links, joints, placements, axes, inertias and shapes."""

from importlib import resources
from pathlib import Path

import numpy as np
import pytest
import yourdfpy

from biped_gaits.robot import urdf_tree

SHIPPED = sorted(Path(str(p)) for p in resources.files("biped_gaits.urdf").iterdir() if p.name.endswith(".urdf"))


def _same(ours, theirs):
    return (ours is None and theirs is None) or np.allclose(ours, theirs, rtol=0.0, atol=1e-15)


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.stem)
def test_the_tree_is_yourdfpys(path):
    ours = urdf_tree.load(path).robot
    theirs = yourdfpy.URDF.load(str(path), build_scene_graph=False, load_meshes=False).robot
    assert [j.name for j in ours.joints] == [j.name for j in theirs.joints]
    for a, b in zip(ours.joints, theirs.joints, strict=True):
        assert (a.type, a.parent, a.child) == (b.type, b.parent, b.child)
        assert _same(a.origin, b.origin) and _same(a.axis, b.axis), a.name
    assert [link.name for link in ours.links] == [link.name for link in theirs.links]
    for a, b in zip(ours.links, theirs.links, strict=True):
        assert (a.inertial is None) == (b.inertial is None)
        if a.inertial is not None:
            assert a.inertial.mass == b.inertial.mass and _same(a.inertial.inertia, b.inertial.inertia)
            assert _same(a.inertial.origin, b.inertial.origin)
        for mine, yours in ((a.visuals, b.visuals), (a.collisions, b.collisions)):
            assert len(mine) == len(yours)
            for s, t in zip(mine, yours, strict=True):
                assert _same(s.origin, t.origin)
                assert (s.geometry.box is None) == (t.geometry.box is None)
                if s.geometry.box is not None:
                    assert _same(s.geometry.box.size, t.geometry.box.size)
                assert (s.geometry.mesh and s.geometry.mesh.filename) == (t.geometry.mesh and t.geometry.mesh.filename)


def test_rpy_is_z_y_x():
    origin = urdf_tree._origin(urdf_tree.ET.fromstring('<origin xyz="1 2 3" rpy="0.1 0.2 0.3"/>'))
    expected = yourdfpy.urdf.tra.compose_matrix(translate=[1, 2, 3], angles=[0.1, 0.2, 0.3])
    assert np.allclose(origin, expected, rtol=0.0, atol=1e-15)
