"""Verification: cases with references and justified tolerances, producing result records.

:mod:`.registry` (cases and their registration), :mod:`.records` (the records and
their JSON Lines files) and :mod:`.runner` (``riser verify``: parallel runs, reuse
of unchanged records) are the framework; :mod:`.cases` holds the cases, one module
per area, built on :mod:`.builders` and compared with :mod:`.references`;
:mod:`.bench` holds the benchmarks ``riser bench`` runs.
"""
