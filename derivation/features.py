"""Model features: what a variant of the model contains, without SymPy.

A :class:`Features` value names what a model contains (3-D or planar, static or
dynamic, torsion, internal flow, rotary inertia, which loads, the tension-strain
law); :data:`PRESETS` are the named feature sets committed in ``generated/`` and
:func:`variant_name` names any feature set.  The derivation of a variant's
system is :func:`derivation.first_order.build_system`; this module imports
neither SymPy nor the derivation, so that the scene analysis can choose a
variant and load its generated module without them.
"""
from __future__ import annotations

import dataclasses
import difflib
import hashlib
from typing import Any, Mapping

LOAD_MODELS = ("general", "strip", "seabed", "waves")
#: Damping models of the dynamic variants (:mod:`derivation.damping`).
DAMPING_MODELS = ("structural", "seabed")
TENSION_STRAIN_LAWS = ("C.21", "C.20")


class FeatureError(ValueError, TypeError):
    """A feature set that does not exist: an unknown option, a wrong type or value (one line)."""


@dataclasses.dataclass(frozen=True)
class Features:
    """What a model contains.

    Attributes
    ----------
    planar : bool
        Motion in the vertical plane Oij without torsion (II.120); else 3-D (II.115).
    dynamic : bool
        Keep velocities and angular velocities (II.115, II.120) and A(s); else the
        statics (II.117, and II.120 without velocities).
    torsion : bool
        Keep the twist Omega^zeta and the torsion equation II.106 (3-D only).
    internal_flow : bool
        Keep the terms in the flow speed c: Coriolis 2c rho_i A_i omega x zeta, the
        effective rigidities (II.109-II.111) and the c-terms of II.100-II.102.
        Contents still count in m and W when this is off.  The static cable has
        none of these terms; the dynamic cable keeps the Coriolis force (II.94).
    rotary_inertia : bool
        Keep the rotary inertia J of II.106-II.108 (dynamic rods only: the cable has
        no moment equations).
    varying_rigidity : bool
        Keep the s-derivatives of EI and GI from (EI Omega)_s in II.106-II.108.
    loads : tuple of str
        ``"general"``: F_H, M_H, Delta, Theta and W as symbolic parameters (II.1, II.2);
        ``"strip"``: the strip-theory load model of :mod:`derivation.loads` (effective
        weight from weights and buoyancy, Morison drag of the current relative to the
        riser, added mass) in place of the general F_H and W;
        ``"seabed"``: contact with a flat seabed at y = y_seabed, a vertical force
        k_seabed * (y_seabed - y) per unit length where y < y_seabed;
        ``"waves"`` (dynamic variants, with ``"strip"``): the strip loads' drag on the
        velocity of the fluid U_f (current + waves) at the node's position in place of the
        current profile, and the fluid acceleration's Froude-Krylov and added-mass inertia
        (:mod:`derivation.wave_loads`).
    tension_strain : str
        ``"C.21"`` (T = EA e, nu = 1/2, the seed's choice) or ``"C.20"``
        (T = EA e + (1 - 2 nu)(p_o A_o - p_i A_i), general Poisson ratio).
    damping : tuple of str
        Dynamic variants only (:mod:`derivation.damping`): ``"structural"``, the
        structural damping Delta = -c_Delta v, Theta = -c_Theta omega (II.1, II.2);
        ``"seabed"``, the seabed's contact damping -c_seabed y_t j where y < y_seabed
        (with the ``"seabed"`` load only).  Empty (the default) leaves the features'
        dictionary, hash and generated code as they were without damping.
    bending : bool
        Keep bending stiffness (the rod).  ``False`` is the cable model (EI = 0): no
        shear, no moments, Q = 0 and, since a cable has no torsional stiffness, the
        gauge psi = 0; the normal force balance fixes the curvature (II.104, II.105
        with Q = 0), leaving T, phi, theta, x, y, z, s* in statics.  With
        ``dynamic`` the velocities v^zeta, v^xi, v^eta join them; the angular
        velocity follows from the Euler-angle rates (II.37-II.39 with psi = 0), so
        the curvature, and with it A of w_s = f + A w_t (II.112), depends on the
        state (see :func:`derivation.first_order.to_first_order`).
    """

    planar: bool = False
    dynamic: bool = False
    torsion: bool = True
    internal_flow: bool = True
    rotary_inertia: bool = True
    varying_rigidity: bool = True
    loads: tuple[str, ...] = ("general",)
    tension_strain: str = "C.21"
    bending: bool = True
    damping: tuple[str, ...] = ()

    def __post_init__(self):
        for name in _FLAG_NAMES:
            value = getattr(self, name)
            # numpy's bool (a comparison of scene values) is a bool; stored as one, so that it hashes so
            if not (isinstance(value, bool) or (getattr(getattr(value, "dtype", None), "kind", "") == "b"
                                                and getattr(value, "ndim", 1) == 0)):
                raise FeatureError(f"features.{name}: expected True or False, got {value!r}")
            object.__setattr__(self, name, bool(value))
        for name, allowed in (("loads", LOAD_MODELS), ("damping", DAMPING_MODELS)):
            value = getattr(self, name)
            if isinstance(value, list):  # a list of names is one: stored as a tuple (hashable)
                value = tuple(value)
                object.__setattr__(self, name, value)
            if not isinstance(value, tuple):
                shown = f"({value!r},)" if isinstance(value, str) else "a tuple"
                raise FeatureError(f"features.{name}: expected a tuple of names from {allowed}, "
                                   f"got {value!r} (write {shown})")
        for ld in self.loads:
            if ld not in LOAD_MODELS:
                raise FeatureError(f"features.loads: unknown load model {ld!r}; expected one of {LOAD_MODELS}")
        if "waves" in self.loads and "strip" not in self.loads:
            raise FeatureError("features.loads: \"waves\" needs \"strip\" (its diameter and coefficients)")
        for dm in self.damping:
            if dm not in DAMPING_MODELS:
                raise FeatureError(f"features.damping: unknown damping model {dm!r}; expected one of {DAMPING_MODELS}")
        if self.tension_strain not in TENSION_STRAIN_LAWS:
            raise FeatureError(
                f"features.tension_strain: {self.tension_strain!r}; expected one of {TENSION_STRAIN_LAWS}")

    def normalised(self) -> "Features":
        """Drop features that have no effect in this combination (so equal models hash equal)."""
        torsion = self.torsion and not self.planar and self.bending
        # The cable has no moment equations for the rotary inertia to enter.
        rotary = self.rotary_inertia and self.dynamic and self.bending
        # Without bending the static flow terms (effective rigidities) have nothing to
        # act on; the dynamic cable keeps the Coriolis force 2 c rho_i A_i omega x zeta.
        flow = self.internal_flow and (self.bending or self.dynamic)
        varying = self.varying_rigidity and self.bending
        # Damping acts on velocities: none in statics; the seabed's only where there is contact.
        damping = tuple(sorted(d for d in set(self.damping)
                               if self.dynamic and (d != "seabed" or "seabed" in self.loads)))
        # Wave loads act on a moving riser in a moving fluid: dynamics only.
        loads = tuple(sorted(ld for ld in set(self.loads) if self.dynamic or ld != "waves"))
        return dataclasses.replace(self, torsion=torsion, rotary_inertia=rotary, internal_flow=flow,
                                   varying_rigidity=varying, loads=loads, damping=damping)

    def as_dict(self) -> dict[str, Any]:
        """The normalised features by name; ``damping`` only when there is some, so that the
        variants without damping keep the dictionary, the hash and the generated text they had."""
        out = dataclasses.asdict(self.normalised())
        if not out["damping"]:
            del out["damping"]
        return out

    def key(self) -> str:
        """A short stable hash of the normalised features (names on-demand variants)."""
        txt = repr(sorted(self.as_dict().items()))
        return hashlib.sha256(txt.encode()).hexdigest()[:12]


#: The true-or-false options of :class:`Features`.
_FLAG_NAMES = tuple(f.name for f in dataclasses.fields(Features) if f.type in ("bool", bool))
_OPTION_NAMES = tuple(f.name for f in dataclasses.fields(Features))
_dataclass_init = Features.__init__


def _checked_init(self, *args, **kwargs):
    """The dataclass's ``__init__``, refusing an unknown option in one line (a misspelt
    ``tension_strian=`` names the option it resembles)."""
    unknown = [k for k in kwargs if k not in _OPTION_NAMES]
    if unknown:
        near = difflib.get_close_matches(unknown[0], _OPTION_NAMES, n=1)
        hint = f" (did you mean {near[0]!r}?)" if near else ""
        raise FeatureError(f"features: unknown option {unknown[0]!r}{hint}; expected some of {', '.join(_OPTION_NAMES)}")
    if len(args) > len(_OPTION_NAMES):
        raise FeatureError(f"features: {len(args)} positional values for the {len(_OPTION_NAMES)} options "
                           f"{', '.join(_OPTION_NAMES)}")
    _dataclass_init(self, *args, **kwargs)


Features.__init__ = _checked_init


#: The committed variants of ``generated/``: name -> features.
PRESETS: dict[str, Features] = {
    "static2d": Features(planar=True, dynamic=False),
    "static3d": Features(planar=False, dynamic=False),
    "dynamic2d": Features(planar=True, dynamic=True),
    "dynamic3d": Features(planar=False, dynamic=True),
}


def variant_name(features: Features) -> str:
    """The preset name of ``features`` if it is one, else ``variant_<key>``."""
    f = features.normalised()
    for name, pf in PRESETS.items():
        if pf.normalised() == f:
            return name
    return f"variant_{f.key()}"


# ----------------------------------------------------------------------------
# a variant in words (the summaries, the JSON and the report name variants so)
# ----------------------------------------------------------------------------
#: How each load model reads (:data:`LOAD_MODELS`).
LOAD_WORDS = {"general": "general loads", "strip": "strip loads (Morison)", "seabed": "seabed",
              "waves": "wave loads (Morison, at the instantaneous position)"}
#: How each damping model reads (:data:`DAMPING_MODELS`).
DAMPING_WORDS = {"structural": "structural damping", "seabed": "seabed damping"}
def feature_words(features: Mapping | None) -> str:
    """A variant's features as words, e.g. ``"planar static rod, seabed, strip loads (Morison)"``.

    Parameters
    ----------
    features : mapping or None
        ``derivation.features.Features.as_dict()`` of the variant (as the records
        carry it): planar, dynamic, bending, torsion, internal_flow,
        rotary_inertia, varying_rigidity, loads, tension_strain (and damping).

    Returns
    -------
    str
        The kind of model (planar or 3-D, static or dynamic, rod or cable), then
        the terms it keeps and its loads; the seed's tension-strain law (C.21) is
        not named, the other is.  ``""`` without features.
    """
    if not isinstance(features, Mapping) or not features:
        return ""
    f = features
    kind = " ".join(["planar" if f.get("planar") else "3-D", "dynamic" if f.get("dynamic") else "static",
                     "rod" if f.get("bending", True) else "cable"])
    kept = [words for key, words in (("torsion", "torsion"), ("internal_flow", "internal flow"),
                                     ("rotary_inertia", "rotary inertia"),
                                     ("varying_rigidity", "varying rigidity"))
            # torsion has no effect in a planar model: not a feature of it
            if f.get(key) and not (key == "torsion" and f.get("planar"))]
    loads = [LOAD_WORDS.get(str(ld), f"{ld} loads") for ld in sorted(_names(f.get("loads")))]
    damping = [DAMPING_WORDS.get(str(d), f"{d} damping") for d in sorted(_names(f.get("damping")))]
    law = [] if f.get("tension_strain", "C.21") == "C.21" else [f"tension-strain law {f['tension_strain']}"]
    return ", ".join([kind, *kept, *loads, *damping, *law])


def _names(v) -> list[str]:
    if isinstance(v, (list, tuple)):
        return [str(x) for x in v]
    return [str(v)] if v else []
