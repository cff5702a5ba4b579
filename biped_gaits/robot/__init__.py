"""The robot: the URDF's tree and its checks, ``Biped`` and ``load_robot``, the planar URDF writer, the paper's robots.

The lowest wing: it imports nothing of ``biped_gaits`` but the root's ``errors``, ``files`` and ``options``.
"""
