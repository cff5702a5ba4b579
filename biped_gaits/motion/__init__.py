"""The motion: what a half step is and what it costs, with the derivatives of both.

Polynomial joint motions (``polynomials``) and their quadrature, the double-contact chart (``charts``), the held
contacts (``contact``) and their dynamics and derivatives (``dynamics``, ``derivatives``), the three kinds of
phase (``phases/``), the transitions (``transitions``), the constraints (``constraints``), the six gaits
(``gaits``), what each limit is (``limits``), and the switch to the compiled core (``compiled``, the C++ twin of
this wing in ``core/``). It imports ``robot`` and nothing above it.
"""
