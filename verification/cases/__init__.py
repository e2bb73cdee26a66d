"""The verification cases, one module per area of :data:`verification.registry.AREAS`.

Each module is named as its area and registers its cases on import
(:func:`verification.registry.load_case_modules`); an area's module may
import a module of its own named ``<area>_<topic>`` that registers more
(:mod:`.mms` imports :mod:`.mms_dynamic`, the time-domain solver's studies;
:mod:`.dynamics` :mod:`.dynamics_waves` and :mod:`.invariance` :mod:`.invariance_time`,
its waves and invariances).
Every case's name starts with ``<area>.``.  A case module holds the compute functions and the
registrations; the problems they solve are built in :mod:`verification.builders`,
the references they compare with are in :mod:`verification.references`.
"""
