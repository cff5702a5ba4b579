"""From your own planar biped URDF to a gait in the browser (see docs/your_own_biped.md).

usage: python examples/your_own_biped.py [OUT_DIR]      (default: out/your_own_biped; a few seconds)
"""

import sys
from pathlib import Path

from biped_gaits.viz import export_html

from biped_gaits import load_robot
from biped_gaits.solve.optimize import optimize

out = Path(sys.argv[1] if len(sys.argv) > 1 else "out/your_own_biped")
out.mkdir(parents=True, exist_ok=True)


def link(name, mass, inertia_yy, com_x, com_z, geometry=""):
    """A URDF link: mass in kg, inertia about y at the mass centre in kg m², mass centre (x, z) in m."""
    return (f'<link name="{name}"><inertial><origin xyz="{com_x} 0 {com_z}"/><mass value="{mass}"/>'
            f'<inertia ixx="{inertia_yy}" ixy="0" ixz="0" iyy="{inertia_yy}" iyz="0" izz="{inertia_yy}"/></inertial>'
            f"{geometry}</link>\n")


def pitch_joint(name, parent, child, y, z, lower, upper, effort, velocity):
    """A revolute joint about +y: origin (y, z) in m, range in rad, effort in N m, velocity in rad/s."""
    return (f'<joint name="{name}" type="revolute"><parent link="{parent}"/><child link="{child}"/>'
            f'<origin xyz="0 {y} {z}"/><axis xyz="0 1 0"/>'
            f'<limit lower="{lower}" upper="{upper}" effort="{effort}" velocity="{velocity}"/></joint>\n')


# 1. A planar biped URDF with its own names: root "pelvis", joints "l_hip_pitch"..., feet "l_foot" and "r_foot"
#    whose sole is a 0.20 m x 0.08 m box (the ankle 0.08 m above it, 0.14 m behind its front edge), no toe or
#    heel frames: they are derived from the box. Thigh 0.32 m, shank 0.36 m, 46.4 kg in all.
sole = '<collision><origin xyz="0.04 0 -0.04"/><geometry><box size="0.2 0.08 0.08"/></geometry></collision>'
parts = ['<?xml version="1.0"?>\n<robot name="strider">\n', link("pelvis", 33.0, 1.6, 0.02, 0.25)]
for s, y in (("l", 0.06), ("r", -0.06)):
    parts += [link(f"{s}_thigh", 2.5, 0.03, 0.0, -0.14), link(f"{s}_shin", 3.0, 0.04, 0.0, -0.16),
              link(f"{s}_foot", 1.2, 0.006, 0.03, -0.04, sole),
              pitch_joint(f"{s}_hip_pitch", "pelvis", f"{s}_thigh", y, 0.0, -1.5, 1.5, 200, 6),
              pitch_joint(f"{s}_knee_pitch", f"{s}_thigh", f"{s}_shin", 0.0, -0.32, 0.0, 2.4, 200, 6),
              pitch_joint(f"{s}_ankle_pitch", f"{s}_shin", f"{s}_foot", 0.0, -0.36, -1.0, 1.0, 200, 6)]
urdf = out / "strider.urdf"
urdf.write_text("".join(parts) + "</robot>\n")
print(f"wrote {urdf}")

# 2. The mapping from the project's roles to these names, in the sidecar strider.toml beside the URDF (so every
#    later load of the URDF -- re-checking, plotting, playback -- finds it); friction is the Coulomb μ.
roles = {"torso": "pelvis", "left_foot": "l_foot", "right_foot": "r_foot"}
roles |= {f"{side}_{joint}": f"{side[0]}_{joint}_pitch" for side in ("left", "right")
          for joint in ("hip", "knee", "ankle")}
mapping = "".join(f'{role} = "{name}"\n' for role, name in roles.items())
urdf.with_suffix(".toml").write_text(f"friction = 0.7\n\n[names]\n{mapping}")
print(f"wrote {urdf.with_suffix('.toml')}")

# 3. Load it: validation, toe and heel from the sole box, the planar floating base (q = [x, z, pitch, 6 joints]).
robot = load_robot(urdf)
leg = robot.legs["left"]
print(f"loaded {robot.name}: {robot.mass:.1f} kg, leg length {robot.leg_length:.3f} m, toe {leg.toe_length:.3f} m "
      f"ahead of and heel {leg.heel_length:.3f} m behind the ankle, {leg.ankle_height:.3f} m above the sole")

# 4. Optimize gait 1 (flat-foot single support, instantaneous double support) at 0.5 m/s (two starts, the cheapest
#    optimum kept; the constraints then refined until they hold between the grid points too; continuations=True
#    would also continue from the optima at 0.4 and 0.6 m/s, for a robot unlike the paper's).
result = optimize(robot, 1, 0.5, output_samples=50)
print(f"gait 1 at 0.5 m/s: {result.status}, cost {result.cost:.1f} N² m s, step {result.step_length:.3f} m, "
      f"half step {result.duration:.3f} s, solved in {result.solver['time_s']:.1f} s")

# 5. Save the result file (schema biped-gaits.result/1; it names the URDF, so it can be re-checked and replayed).
saved = result.save(out / "strider_gait1_0.5.json")
print(f"wrote {saved}")

# 6. A self-contained HTML page that plays the walk in the browser (open it; no server needed).
page = export_html(result, out / "strider_gait1_0.5.html")
print(f"wrote {page}: open it in a browser")
