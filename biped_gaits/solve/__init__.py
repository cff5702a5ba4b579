"""The solve: a gait at a speed, from its nonlinear program to its result file.

A gait's nonlinear program (``problem``), its starts (``starts``), the refinement of its grid (``refinement``),
``optimize`` and its starts side by side (``forks``, and ``live``: the progress board they share), what limits an
optimum (``explanations``) and the result file (``result``).

It imports ``motion``, ``robot`` and ``optim``, and nothing above them.
"""
