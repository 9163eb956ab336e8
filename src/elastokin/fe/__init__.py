"""Beam finite elements and the structure of a pose: the element matrices (:mod:`.elements`),
a link's model and the pose's geometry (:mod:`.assembly`), the system matrices of the links tied
to the platform (:mod:`.system`), block-arrow linear algebra (:mod:`.arrow`) and its compiled
kernels (:mod:`.kernels`).

The elements know nothing of the assembly; the assembly knows the mechanism only through the
arrays it is given.
"""
