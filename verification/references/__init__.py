"""Independent references: closed forms, each with its source, and a second way to each.

Nothing here calls the solvers under test; the verification cases
(:mod:`verification.cases`) compare the solvers with these numbers.

* :mod:`.statics` -- Euler loads, the elastica (load, shape, the ends meeting),
  the heavy column, Greenhill's twisted rod, the extensible catenary's ODE, and
  a second way to each (shooting, ODE integration, Chebyshev eigenvalues);
* :mod:`.dynamics` -- frequencies of strings and beams, divergence and flutter
  of pipes conveying fluid (Gregory & Paidoussis's exact method), Beck's column;
* :mod:`.helix` -- the Kirchhoff helix, an exact 3-D equilibrium;
* :mod:`.waves` -- axial waves in a taut bar: d'Alembert's solution, and the bar's
  modes as a second way.
"""
