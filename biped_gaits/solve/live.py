"""What the starts of one ``optimize`` call report while they run, across the processes they fork onto.

A ``Board`` is shared memory created before the starts fork (``biped_gaits.solve.forks``): each start writes its
latest SQP iteration, cost (N² m s) and largest constraint violation into its own row, and the process that
created the board shows the leading start, through its ``show`` callback, each time it posts a row itself.
"""

from __future__ import annotations

import math
import multiprocessing
import os
from collections.abc import Callable, Sequence
from dataclasses import dataclass

FEASIBLE = 1e-6
"""Largest violation (the constraints' scaled units) of a start that counts as feasible when ranking them."""
FIELDS = 3
"""A row: iteration, cost, violation."""


@dataclass(frozen=True)
class Leading:
    """The leading start: the feasible one with the lowest cost, else the least violated one."""

    start: str
    iteration: int
    cost: float
    """N² m s."""
    violation: float

    def __str__(self) -> str:
        return (f"{self.start} start: iteration {self.iteration}, cost {self.cost:.5g} N² m s, violation "
                f"{self.violation:.1g}")


class Board:
    """The rows of ``starts``, shared with forked processes; ``show`` is called in the creating process only."""

    def __init__(self, starts: Sequence[str], show: Callable[[Leading], None]):
        self.starts = list(dict.fromkeys(starts))
        self.show = show
        self._owner = os.getpid()
        self._rows = multiprocessing.RawArray("d", [math.nan] * (FIELDS * len(self.starts)))

    def post(self, start: str, iteration: int, cost: float, violation: float) -> None:
        """Record a start's iteration; in the creating process, show the leading start."""
        row = FIELDS * self.starts.index(start)
        self._rows[row:row + FIELDS] = [float(iteration), cost, violation]
        if os.getpid() == self._owner:
            self.show(self.leading())

    def leading(self) -> Leading:
        """The leading start among those that have posted (the first start before any has)."""
        posted = [(name, self._rows[FIELDS * k:FIELDS * k + FIELDS]) for k, name in enumerate(self.starts)]
        posted = [(name, row) for name, row in posted if not math.isnan(row[0])]
        if not posted:
            return Leading(self.starts[0], 0, math.nan, math.nan)
        name, (iteration, cost, violation) = min(
            posted, key=lambda item: (item[1][2] > FEASIBLE, item[1][1] if item[1][2] <= FEASIBLE else item[1][2]))
        return Leading(name, int(iteration), cost, violation)
