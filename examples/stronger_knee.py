"""Which motor is worth upgrading? Ask the optimum, upgrade it in a copy of the URDF, and check the answer.

    python examples/stronger_knee.py

Prints the binding limits of table3's gait 1 at 0.5 m/s with what each costs, raises the URDF limit (a joint's
effort or velocity) whose 1 % buys the most, by 5 %, in a copy of the URDF, solves the gait again from the
optimum, and prints the predicted cost change against the obtained one.
"""

import shutil
import tempfile
import xml.etree.ElementTree as ET
from importlib import resources
from pathlib import Path

import biped_gaits
from biped_gaits.solve.explanations import format_explanation

ROBOT, GAIT, SPEED = "table3", 1, 0.5  # a shipped robot, gait 1 (flat foot + impact), m/s
RAISE = 0.05  # raise the chosen limit by 5 %

# 1. The optimal gait and what limits it.
result = biped_gaits.optimize(ROBOT, GAIT, SPEED)
explanation = biped_gaits.explain(result)
print(format_explanation(explanation))

# 2. The URDF limit (torque: <limit effort>, speed: <limit velocity>) whose relaxation pays most.
motors = [b for b in explanation.bindings if b.limit.kind in ("torque", "velocity")]
best = max(motors, key=lambda b: abs(b.relative or 0.0))
attribute = "effort" if best.limit.kind == "torque" else "velocity"
new_value = best.limit.value * (1 + RAISE)
print(f"\nworth raising: {best.limit.name} of {', '.join(best.limit.joints)}, {best.limit.value:g} -> "
      f"{new_value:g} {best.limit.unit} (URDF <limit {attribute}>)")

# 3. A copy of the URDF (and its .toml: armature, friction) with that limit raised on both legs.
folder = Path(tempfile.mkdtemp())
source = Path(str(resources.files("biped_gaits.urdf") / f"{ROBOT}.urdf"))  # a shipped robot's, in the package
shutil.copy(source.with_suffix(".toml"), folder / f"{ROBOT}_upgraded.toml")
tree = ET.parse(source)
for joint in tree.getroot().iter("joint"):
    if joint.get("name") in best.limit.joints:
        joint.find("limit").set(attribute, repr(new_value))
upgraded = folder / f"{ROBOT}_upgraded.urdf"
tree.write(upgraded)

# 4. Solve again from the optimum with the upgraded robot; compare with the prediction (first order).
again = biped_gaits.optimize(upgraded, GAIT, SPEED, start=result.parameters)
predicted = best.sensitivity * (new_value - best.limit.value)
before, after = result.solver["grid_cost"], again.solver["grid_cost"]
print(f"re-solved: {again.status}; cost on the optimizer's grid {before:.2f} -> {after:.2f} N² m s")
print(f"predicted {predicted:+.2f} N² m s ({100 * predicted / before:+.2f} %), obtained {after - before:+.2f} N² m s "
      f"({100 * (after - before) / before:+.2f} %)")
