"""The study: gaits over speeds (``sweeps.sweep``) into a resumable folder of result files (``store``).

It imports ``solve`` and the wings below, never ``audit``, ``viz`` or ``cli``.
"""
