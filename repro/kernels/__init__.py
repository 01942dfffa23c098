"""Compiled kernels of the hot paths (numba ``njit(cache=True)``).

Each kernel is the runtime form of a reference implementation elsewhere in the package
(numpy or plain floats), which the tests compare it against:

* :mod:`.geometry`: the arm points of one configuration and of the 27 neighbours
  (:func:`repro.robot.kinematics.arm_points`, :class:`~repro.robot.kinematics.
  NeighbourKinematics`), the Table 2 test and the capsule-ball clearances
  (:mod:`repro.world.collision`), the single-configuration check;
* :mod:`.field`: the resultant force of Eq. (16) (:class:`repro.planners.field.Field`) and
  the point-APF path of Sec. 4.2.1 (:func:`repro.planners.improved.virtual_target.
  point_path`), in the same floating-point order as the plain-float reference;
* :mod:`.step`: one Sec. 4.3 step (4)-(7): limits, collisions, forces and the ranking of
  :func:`repro.planners.neighbours.select`;
* :mod:`.motion`: the exact adaptive motion test of :func:`repro.planners.motion.certify`,
  halves evaluated level by level in the same order, so its counts are the same (up to
  last-bit ties).

The kernels take arrays and floats only.  They are compiled at first use and cached on disk
next to the module (numba's ``cache=True``), so only the first run of a fresh install pays
the compile time.  When numba's cache cannot be used (no writable folder, a damaged or
unwritable entry) they compile without it, saying so once on stderr (:mod:`.jit`).
"""
