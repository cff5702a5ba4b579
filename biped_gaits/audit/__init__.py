"""The audit: a result re-checked from its URDF alone, and by a second engine.

``verify.check_result`` re-checks the physics and the constraints from the URDF and the result file; ``mujoco_check``
asks MuJoCo. It reads results of ``solve`` and imports nothing above it.
"""
