"""Benchmarks, each run by ``riser bench NAME`` (its ``main()``) and measured by a speed case.

* :mod:`.statics` -- work-precision of solve_static against scipy's solve_bvp;
* :mod:`.codegen` -- regeneration time, generated against hand-written code;
* :mod:`.modes` -- shift-invert against dense QZ on a real riser's modes;
* :mod:`.variants` -- static3d against static2d on a planar problem;
* :mod:`.hard` -- the hard-case matrix as a table;
* :mod:`.moordyn_peer` -- MoorDyn (the optional extra ``peers``) on one line in harmonic
  surge, the peer of the time-domain dynamics (``python -m verification.bench.moordyn_peer``).
"""
