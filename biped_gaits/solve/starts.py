"""Where a solve starts: the kinematic guesses, the knee-range homotopy and the flat-foot embedding.

These problems have many local optima, and which one a solver reaches depends on its start. ``optimize`` runs
a small deterministic portfolio of the starts below (``default(problem)``, or the first ``starts`` of
``ordered(problem)``) and keeps the cheapest optimum:

``flat_foot`` (gaits 4-6)
    the optimum of the same gait without the toe rotation (gait 1, 2 or 3 at the same speed, from its own
    knee homotopy) with a short toe rotation inserted before touchdown (``embed_flat_foot``).
``homotopy``
    the knee range's lower end as a homotopy parameter: the kinematic guess solved with the knees free to
    stretch fully, then with the lower end at half its value, then at its value, each from the last optimum
    (``knee_homotopy``). With the paper robots' 6° range the kinematic guess alone lands gait 1 of table3 at
    0.5 m/s in an optimum four times dearer (3195 instead of 749 N² m s).
``kinematic``
    ``problem.kinematic_guess`` (``KinematicShape()``).
``long_step``, ``bent_knees``, ``long_toe``
    kinematic guesses of other shapes: a step of 0.9 leg lengths; knees bent 0.3 rad; a toe rotation of 30 %.
``slower``, ``faster``
    continuation in speed: the same gait at ``NEIGHBOUR_SPEEDS`` times the speed (0.8, 1.2), solved from the first
    ``DEFAULT_STARTS`` starts of ``ordered`` there, and each optimum found there solved again at the speed (none
    where that speed is above the gait's ``fastest_bound``).

The order (``ORDER``) is measured (``python benchmarks/starts.py``, every start alone on 18 cases of the three
robots): the flat-foot gaits reach their best from the homotopy, the toe-rotation gaits from the flat-foot
embedding or the kinematic guess, whichever; the toe gaits' homotopy reaches the same optima as those two but
slowly at low speeds (table3's gait 4 at 0.4 m/s: 500 iterations, the embedding 111).

``optimize``'s default (``default``) is the first ``DEFAULT_STARTS`` of ``ordered``; ``continuations=True`` adds
the two continuations in speed, which are in no ``ORDER`` (``starts=N`` tries the first N of ``ordered``); a
sweep, which continues in speed itself, runs the starts of ``ordered`` alone. The continuations are measured on
iCub (``python benchmarks/humanoids.py --trust --robots icub --speeds 0.33,0.4``), where the first two starts
alone missed the best known optimum by 2.2 to 13 % in four of 12 cases: no kinematic shape reached those basins
reliably (1 to 4 of 14 to 28 shapes per case), continuation from 2 to 6 of 11 neighbouring speeds did, and 0.8
with 1.2 reaches all four; they cost 2 to 7 times the time of a call (``python benchmarks/speed_continuations.py``):
on the paper robots they found no cheaper optimum, so they are not in the default.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from ..motion import charts
from ..motion.gaits import GAITS, STANCE, half_step
from ..options import DEFAULT_STARTS, NEIGHBOUR_SPEEDS, GaitOptions
from .problem import GaitProblem, KinematicShape, fastest_bound

PORTFOLIO = ("flat_foot", "homotopy", "kinematic", "long_step", "bent_knees", "long_toe", "slower", "faster")
"""Every start by name."""
ORDER = {"without_toe_rotation": ("homotopy", "kinematic", "long_step", "bent_knees"),
         "with_toe_rotation": ("flat_foot", "kinematic", "homotopy", "long_step", "long_toe", "bent_knees")}
"""The order in which ``optimize`` tries the starts, for the gaits without and with the toe rotation."""
SHAPES = {"kinematic": KinematicShape(), "bent_knees": KinematicShape(knee=0.3),
          "long_step": KinematicShape(step=0.9), "long_toe": KinematicShape(toe_share=0.3)}
"""The kinematic starts of ``PORTFOLIO``."""
FLAT_FOOT_GAIT = {4: 1, 5: 2, 6: 3}
"""The gait without the toe rotation of each toe-rotation gait (Table 1)."""
EMBEDDED_ROTATIONS = ((0.01, 1e-3), (0.003, 1e-4))
"""The toe rotations ``embed_flat_foot`` tries, in order, until one has a time law: (duration s, stance foot
pitch at its end rad). The 3 ms, 1e-4 rad rotation leaves the flat-foot gait all but unchanged (the heel 0.02 mm
up on table3; its rate at touchdown, ``2 ε ṡ``, 0.07 rad/s). Which one the SQP converges from fastest depends
on the case (``python benchmarks/embedding.py``, table3, iterations of the solve from each): gait 4 at 1.2 m/s
189 from 3 ms, 177 from 10 ms, 64 from 30 ms; gait 5 at 1.2 89, 109, 36; gait 6 at 1.2 125, 107, 92; gait 4
at 0.6 87, 81, 77; gait 4 at 0.3 30, 71, 97; gait 5 at 0.3 97, 138, 123; gait 6 at 0.4 the iteration limit
from 3 and 30 ms, 148 from 10 ms. The 10 ms one is the only one that ends optimal in all seven, with the same
optima."""


def ordered(problem: GaitProblem) -> list[str]:
    """The starts of ``ORDER`` that apply to ``problem``, in order."""
    kind = "with_toe_rotation" if GAITS[problem.gait].toe_rotation else "without_toe_rotation"
    return [name for name in ORDER[kind] if applicable(problem, name)]


def default(problem: GaitProblem, continuations: bool = False) -> list[str]:
    """``optimize``'s default starts: the first ``DEFAULT_STARTS`` of ``ordered``.

    With ``continuations``, then the continuations in speed (``NEIGHBOUR_SPEEDS``).
    """
    return [*ordered(problem)[:DEFAULT_STARTS], *(NEIGHBOUR_SPEEDS if continuations else ())]


def applicable(problem: GaitProblem, name: str) -> bool:
    """Whether the start ``name`` differs from the others for this gait and robot."""
    if name in NEIGHBOUR_SPEEDS:
        return NEIGHBOUR_SPEEDS[name] * problem.speed <= fastest_bound(problem.robot, problem.gait, problem.options)[0]
    if name == "homotopy":
        return problem.robot.knee_floor > 0.0
    if name in ("flat_foot", "long_toe"):
        return GAITS[problem.gait].toe_rotation
    return name in SHAPES


def knee_homotopy(problem: GaitProblem) -> list[GaitOptions]:
    """The problems of the knee homotopy, the last one ``problem``'s: knee lower end 0, half of it, all of it."""
    floor = problem.robot.knee_floor
    ranges = problem.options.joint_ranges
    return [replace(problem.options, joint_ranges=(*ranges, ("knee", fraction * floor, None)))
            for fraction in (0.0, 0.5)] + [problem.options]


def embed_flat_foot(problem: GaitProblem, flat: np.ndarray) -> np.ndarray:
    """Parameters of the toe-rotation gait ``problem`` from an optimum ``flat`` of its flat-foot gait.

    The first rotation of ``EMBEDDED_ROTATIONS`` whose time law exists (``embedded_rotation``); the last one
    when none has.
    """
    for duration, pitch in EMBEDDED_ROTATIONS:
        embedded = embedded_rotation(problem, flat, duration, pitch)
        if problem.values(problem.scaled(embedded)).regular:
            break
    return embedded


def embedded_rotation(problem: GaitProblem, flat: np.ndarray, duration: float, pitch: float) -> np.ndarray:
    """The flat-foot optimum ``flat`` whose last ``duration`` seconds (s) become a toe rotation.

    The flat-foot gait's half step is kept, except that its last ``duration`` becomes a toe rotation: it ends at
    touchdown with the stance foot pitched by ``pitch`` (rad; a path pitch ``ε s²``: it starts flat and still);
    heel-off is that touchdown configuration moved back along the flat-foot gait's touchdown joint velocity by
    the rotation's duration, with that velocity; ``ṡ(0)`` is one over the duration.
    """
    robot, gait = problem.robot, problem.gait
    flat_gait = FLAT_FOOT_GAIT[gait]
    flat_problem = GaitProblem(robot, flat_gait, problem.speed, problem.options)
    p = flat_problem.layout.unpack(np.asarray(flat, dtype=float))
    touchdown_phase = half_step(robot, flat_gait, flat, problem.options).phases[0]
    v_touch = touchdown_phase.v[-1][3:]
    values = {name: p[name] for name in ("step", "duration", "middle") + (("ds_final", "ds_final_rates",
              "ds_duration", "front_force") if GAITS[gait].double_support else ())}
    values["duration"] = p["duration"] - duration
    values["touchdown"] = np.concatenate([[pitch], p["touchdown"]])
    free = np.array([True, GAITS[gait].double_support, True, True, True])
    chart = np.zeros(5)
    chart[free] = values["touchdown"]
    q_touch, _ = charts.double_contact_configuration(robot, STANCE, float(p["step"][0]), chart)
    values["heel_off"] = q_touch[3:] - v_touch * duration
    values["heel_off_rates"] = v_touch
    values["log_initial_rate"] = np.array([math.log(1.0 / duration)])
    # Path slopes per unit ṡ: the pitch's 2ε, then the joint rates (gait 4) or the free chart coordinates' rates
    # (gaits 5, 6) of the flat-foot gait times the rotation's duration.
    rates = v_touch if GAITS[gait].impact else p["touchdown_rates"]
    values["touchdown_rates"] = np.concatenate([[2.0 * pitch], rates * duration])
    return np.clip(problem.layout.pack(values), problem.layout.lower, problem.layout.upper)
