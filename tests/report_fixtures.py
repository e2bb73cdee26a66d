"""Synthetic records of every shared convention, for the report tests (no case is run)."""
from __future__ import annotations

import math

from verification.records import Record


#: A validity warning two records of one case carry (the dashboard lists it once).
STRAIN_WARNING = "the strain T/EA reaches 0.4 at s = 10 m, beyond the small-strain model's 0.01"


def rec(case, area, value, reference, passed, variant="v", metric="m", tolerance=0.0, sense="two_sided",
        units="", **details) -> Record:
    return Record(case=case, variant=variant, metric=metric, value=value, reference=reference, tolerance=tolerance,
                  passed=passed, wall_time=0.5, units=units, area=area, code_hash="c" * 64, derivation_hash="d" * 64,
                  details={"sense": sense, "comparison": "absolute", "command": f"riser verify -k '{case}' --force",
                           "recorded_at": "2026-12-13T10:00:00Z", **details})


def line_spec(title, x_label="h [m]", y_label="error [-]", log=True, n=5, kind="line"):
    h = [2.0 ** -k for k in range(n)]
    return {"title": title, "x_label": x_label, "y_label": y_label, "log_x": log, "log_y": log, "kind": kind,
            "series": [{"label": "computed", "x": h, "y": [v ** 4 for v in h], "role": "computed"},
                       {"label": "slope 4", "x": h, "y": [1.1 * v ** 4 for v in h], "role": "reference"}],
            "command": "riser verify -k mms --force"}


#: Features of a planar static rod on a seabed under strip loads, as the records carry them
#: (derivation.features.Features.as_dict()); WP_VARIANT is its hashed name.
WP_FEATURES = {"planar": True, "dynamic": False, "torsion": False, "internal_flow": False, "rotary_inertia": False,
               "varying_rigidity": False, "loads": ["seabed", "strip"], "tension_strain": "C.21", "bending": True}


def _variant_name(features: dict) -> str:
    from derivation.features import Features, variant_name
    return variant_name(Features(**{**features, "loads": tuple(features["loads"])}))


WP_VARIANT = _variant_name(WP_FEATURES)


def work_precision_spec() -> dict:
    """The one figure every record of a work-precision study carries (as speed.statics does)."""
    return {"title": "work-precision, catenary riser: curvature error vs wall time", "x_label": "wall time [s]",
            "y_label": "max |Omega_eta - ref| / max |Omega_eta| [-]", "log_x": True, "log_y": True, "kind": "line",
            "series": [{"label": "riser collocation", "x": [0.01, 0.02, 0.04], "y": [1e-4, 1e-7, 1e-10],
                        "role": "computed"},
                       {"label": "scipy.integrate.solve_bvp", "x": [0.1, 0.3, 0.9], "y": [1e-4, 1e-6, 1e-8],
                        "role": "reference"}],
            "command": "riser bench statics"}


def records() -> list[Record]:
    """One or more records of each section's convention, including a failure of each kind."""
    out = [
        rec("ledger.status_agreement", "ledger", 3.0, 3.0, True, metric="count[verified]", units="entries"),
        rec("mms.static2d.clamped-loaded", "mms", 4.004, 4.0, True, variant="static2d/clamped-loaded/order 4",
            metric="observed_order", tolerance=0.1, h=[12.5, 6.25, 3.125, 1.5625], error=[6e-5, 4e-6, 2.4e-7, 1.5e-8],
            expected_order=4, figures=[line_spec("MMS static2d order 4")]),
        rec("mms.static3d.pinned-pinned", "mms", 7.5, 8.0, False, variant="static3d/pinned-pinned/order 8",
            metric="observed_order", tolerance=0.1, h=[50.0, 25.0, 12.5, 6.25], error=[2e-4, 9e-7, 3e-9, 1e-11],
            expected_order=8),  # no figure spec: the report draws one from h and error
        rec("limits.buckling.elastica.pinned-pinned", "limits", 0.089, 0.089, True, variant="P/P_cr=1.01",
            metric="deflection/L", tolerance=1e-7),
        rec("limits.buckling.elastica.pinned-pinned", "limits", 0.254, 0.254, True, variant="P/P_cr=1.1",
            metric="deflection/L", tolerance=1e-7, warnings=[STRAIN_WARNING]),
        rec("limits.buckling.elastica.pinned-pinned", "limits", 0.394, 0.394, True, variant="P/P_cr=1.5",
            metric="deflection/L", tolerance=1e-7, warnings=[STRAIN_WARNING, "the cable (EI = 0) is in compression"]),
        rec("limits.catenary.cable_suspended", "limits", 1e-12, 0.0, True, metric="max_diff[x, y]/L", tolerance=1e-8,
            figures=[line_spec("catenary shape", "x [m]", "y [m]", log=False)]),
        rec("benchmark.heavy_column.chebyshev", "benchmark", 7.837, 7.837, True, metric="q L^3/EI"),
        rec("invariance.planar_vs_3d", "invariance", 2e-3, 0.0, False, metric="max_rel_diff", tolerance=1e-9),
        # dynamics: stability map records and a root locus
        *[rec("dynamics.stability_map", "dynamics", u, u * (1 + 1e-3), True, variant=f"beta={b}", metric="u_cr",
              tolerance=0.005, beta=b, omega_cr=10.0 + b, omega_cr_reference=10.0 + b,
              source="Gregory & Paidoussis (1966), table 1")
          for b, u in ((0.1, 5.6), (0.3, 7.0), (0.5, 9.3))],
        rec("dynamics.root_locus", "dynamics", 0.0, None, None, metric="locus", sense="info",
            figures=[{"title": "root locus beta = 0.3", "x_label": "Re omega [-]", "y_label": "Im omega [-]",
                      "log_x": False, "log_y": False, "kind": "argand",
                      "series": [{"label": "mode 1", "x": [3.5, 4.0, 5.0], "y": [0.5, 0.1, -0.2], "role": "computed"}],
                      "command": "riser verify -k root_locus"}]),
        # speed: work-precision per (problem, solver), and a target; every record of the
        # study carries the study's figure and the features of its (hashed) variant
        rec("speed.statics.collocation", "speed", 1e-10, None, None, variant=WP_VARIANT, metric="work_precision",
            sense="info", problem="catenary riser", solver="riser collocation", error_metric="max relative error",
            points=[{"tol": t, "error": t * 0.3, "time_s": 0.01 / t ** 0.1, "nodes": 50, "success": True}
                    for t in (1e-4, 1e-6, 1e-8, 1e-10)], features=WP_FEATURES, figures=[work_precision_spec()]),
        rec("speed.statics.solve_bvp", "speed", 1e-8, None, None, variant=WP_VARIANT, metric="work_precision",
            sense="info", problem="catenary riser", solver="scipy.integrate.solve_bvp",
            error_metric="max relative error",
            points=[{"tol": t, "error": t * 3, "time_s": 0.1 / t ** 0.15, "nodes": 500, "success": t > 1e-9}
                    for t in (1e-4, 1e-6, 1e-8, 1e-10)], features=WP_FEATURES, figures=[work_precision_spec()]),
        rec("speed.statics.target", "speed", 6.5, 10.0, False, variant=WP_VARIANT,
            metric="speedup_vs_solve_bvp_at_1e-8", sense="at_least", features=WP_FEATURES,
            figures=[work_precision_spec()]),
        # several records of one case with one figure (the case's convergence study)
        *[rec("dynamics.scene.catenary", "dynamics", 1.0 + k, None, None, variant=WP_VARIANT,
              metric=f"period mode {k + 1}", sense="info", units="s",
              figures=[line_spec("catenary riser: convergence of the lowest eigenvalues", "n [-]",
                                 "max relative change n -> 1.5 n [-]")])
          for k in range(3)],
        rec("speed.codegen.generated_vs_hand", "speed", 1.2, 2.0, True, metric="time_ratio[generated/hand]",
            sense="at_most"),
        # hard cases
        rec("hard.boundary_layer.1e-6", "hard", 1.0, 1.0, True, metric="converged", group="boundary layer",
            converged=True, status=0, error=3e-9, time_s=1.2, reason="converged"),
        rec("hard.euler_singularity", "hard", 0.0, 1.0, False, metric="converged", group="singularity",
            converged=False, status=4, error=None, time_s=0.3, reason="theta reached pi/2 at s = 3 m"),
        # model variants
        rec("invariance.variants.steel_catenary_riser", "invariance", 1.8e-16, 0.0, True, variant="scene",
            metric="max_rel_diff", tolerance=1e-5, scene="steel_catenary_riser", variant_name="x",
            reasons=["planar: ...", "seabed contact: ..."], states=["T", "Q_xi", "Omega_eta", "phi", "x", "y", "s_star"],
            terms_off=["out-of-plane unknowns", "torsion"], solve_time_s=0.27, full_variant="variant_3d",
            full_time_s=0.69, speedup=2.5, figures=[line_spec("scene shape", "x [m]", "y [m]", log=False)]),
        # a case that raised
        rec("limits.catenary.cable_touchdown", "limits", math.nan, None, False, metric="end T",
            error="RuntimeError: cable: solver failed (status 1): Newton did not converge; residual 3.2e-3"),
        # a record of an area the report does not know
        rec("misc.something", "", 1.0, 1.0, True),
    ]
    return out


def long_ledger_records() -> list[dict]:
    """Ledger records whose formulas are as long as the seed's longest (II.100, II.41,
    II.94, the exact II.10) and a long formula that does not convert to MathML.

    The LaTeX is written by the ledger's own :func:`derivation.ledger.to_latex`, so the
    shapes (sums in brackets, tuples of matrices, matrices of fractions) are the
    ledger's.
    """
    import sympy as sp
    from derivation.ledger import to_latex

    J = sp.symbols("J^xx J^yy J^zz J_i^xx J_i^yy J_i^zz", real=True)
    w = sp.symbols("omega^zeta omega^xi omega^eta Omega^zeta Omega^xi Omega^eta", real=True)
    c, e, lhs = sp.symbols("c e dHC_dt", real=True)
    # II.100: a sum of products, with a bracketed sum inside a bracketed sum
    nested = sp.Mul(c, sp.Add(*[J[k] * sp.Add(*[2 * w[j] * w[(j + k) % 6] for j in range(4)]) for k in range(3)],
                              evaluate=False), evaluate=False)
    long_sum = sp.Eq(lhs, sp.Add(*[J[i % 6] * w[i % 6] * w[(i + 1) % 6] * c ** (i % 3) for i in range(24)]) + nested)
    # II.41: a tuple of three matrix equations
    col = sp.Matrix([w[0] * sp.cos(w[1]) * sp.sin(w[2]) - w[3] * sp.sin(w[4]),
                     w[1] * sp.cos(w[2]) * sp.cos(w[0]) + w[4] * sp.sin(w[5]), 0])
    tup = tuple(sp.Eq(sp.Matrix(sp.symbols(f"a{k}:3")), col * (k + 1)) for k in range(3))
    # II.94: a matrix equation with long rows
    rows = sp.Matrix([sp.Add(*[J[(i + j) % 6] * w[j] * w[(i + 2 * j) % 6] for j in range(6)]) for i in range(3)])
    wide = sp.Eq(rows, sp.zeros(3, 1))
    # II.10 exact: a matrix of fractions
    exact = sp.Eq(sp.Matrix(w[3:]), sp.Matrix([(w[0] * sp.sin(w[1]) * sp.cos(w[2]) + w[2] * sp.cos(w[1])) / (e + 1)
                                               for _ in range(3)]))

    def record(eq, printed, derived, exact_=""):
        return {"eq": eq, "section": "II.12", "title": "long", "status": "verified", "printed": printed,
                "derived": derived, "exact": exact_, "note": "n", "agree": True, "check": "symbolic",
                "check_detail": "difference expands to zero"}

    unparsable = r"\nosuchcommand{x} = " + " + ".join(rf"J_{{{i}}} \omega^{{{i}}}" for i in range(90))
    return [
        record("II.41", to_latex(tup), to_latex(tup)),
        record("II.94", to_latex(wide), to_latex(wide)),
        record("II.100", to_latex(long_sum), to_latex(long_sum)),
        record("II.10", to_latex(sp.Eq(sp.Matrix(w[3:]), sp.Matrix(w[:3]))), to_latex(sp.Eq(sp.Matrix(w[3:]),
                                                                                               sp.Matrix(w[:3]))),
               to_latex(exact)),
        record("II.7", unparsable, to_latex(long_sum)),
    ]
