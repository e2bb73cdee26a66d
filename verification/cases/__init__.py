"""The verification cases, one module per area of :data:`verification.registry.AREAS`.

Each module is named as its area and registers its cases on import
(:func:`verification.registry.load_case_modules`); every case's name starts
with ``<area>.``.  An area's cases may live in further modules named
``<area>_<topic>`` whose ``register_cases`` the area's module calls
(:mod:`.dynamics_time`, from :mod:`.dynamics`).  A case module holds the compute functions and the
registrations; the problems they solve are built in :mod:`verification.builders`,
the references they compare with are in :mod:`verification.references`.
"""
