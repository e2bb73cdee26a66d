"""The problems the verification cases and benchmarks solve, and the computations on them.

* :mod:`.columns`, :mod:`.rods` -- buckling columns (static2d) and twisted or
  anisotropic rods (static3d) under continuation;
* :mod:`.cables` -- the cable and the heavy rod between two points (catenary
  limits, frame invariances);
* :mod:`.helix` -- the Kirchhoff helix as a boundary-value problem;
* :mod:`.mms` -- manufactured solutions and their convergence studies (statics);
* :mod:`.mms_dynamic` -- manufactured solutions of the time-domain solver, orders in time and space;
* :mod:`.pipes` -- straight pipes and columns on the dynamic variants;
* :mod:`.oscillations` -- a scene started in one of its modes and integrated in time,
  and the measurements of its period, growth rate and shape;
* :mod:`.scenes` -- the example scenes with their chosen and the full 3-D model;
* :mod:`.time_domain` -- scenes simulated in time: the taut bar with a velocity step, the
  SCR surging (planar, 3-D, rotated about the vertical);
* :mod:`.hard` -- the hard-case matrix under wall-clock budgets.
"""
