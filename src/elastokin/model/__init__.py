"""The robot and its motion: the case configuration, materials and sections, the mechanism
(limbs, joints, platform), the platform trajectory and the limbs' kinematics.

Depends on nothing else of the package but :mod:`elastokin.errors`.
"""
