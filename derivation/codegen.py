"""Code generation: a derived first-order system -> a NumPy module in ``generated/``.

The pipeline is a chain of small pure functions; each stage's input and output:

1. :func:`symbolic_parts`
   ``FirstOrderSystem`` -> :class:`SymbolicParts`: the N rows of f, the
   structurally non-zero entries ((i, j), expr) of the Jacobian d f / d w and of
   A (row-major order), all as SymPy expressions; where A depends on the state
   (the dynamic cable) also those of A_jac = d(A(w) u)/dw.
2. :func:`collect_node_factors`
   :class:`SymbolicParts` -> :class:`SymbolicParts`: in every sum, the terms with
   the same node-dependent factor (a product of states, s and functions of
   them) are merged, their parameter coefficients summed, e.g.
   ``EI_xi*Ox*Oe - EI_eta*Ox*Oe`` -> ``(EI_xi - EI_eta)*Ox*Oe``: distributivity
   only, so the value is unchanged up to round-off, but the coefficient is then
   computed once on scalars and the product once on arrays.
3. :func:`common_subexpressions`
   :class:`SymbolicParts` -> :class:`ReducedParts`: one ``sympy.cse`` over f,
   d f / d w and A together (symbols ``_x0, _x1, ...`` from
   ``numbered_symbols('_x')``, ``optimizations=None``: deterministic and fast),
   so a subexpression shared by f and its Jacobian is named once (A_jac joins
   the same CSE where it exists).
4. :func:`local_names`
   ``FirstOrderSystem`` -> {Symbol: identifier}: the Python local name of every
   state, parameter, time derivative u of A_jac and of ``s`` (reserved names get
   a trailing ``_``).
5. :func:`function_body`
   :class:`ReducedParts` + which outputs + names -> :class:`FunctionBody`: the
   statements one generated function needs (the CSE replacements its outputs
   depend on, in dependency order; the states and parameters they read), each
   printed by :class:`RiserNumPyPrinter` (a ``NumPyPrinter`` that prints states
   and parameters as local names, small integer powers as products, and puts
   the parameter-only factors of a product first so they combine as scalars).
6. :func:`render_body`
   ``FirstOrderSystem`` + bodies -> the module text below the banner, rendered
   from ``derivation/templates/module.py.j2``.
7. :func:`add_banner`
   module text -> the full file text: a fixed banner (generator and version,
   SymPy version, derivation hash ``FirstOrderSystem.signature()``, content hash
   sha256 of the text below the banner, "DO NOT EDIT") on top.
8. :func:`write_variants` / :func:`check_variants`
   preset names -> files in ``generated/`` (and ``generated/__init__.py``, the
   registry) / the list of problems of an existing ``generated/``.

:func:`generate_source` runs stages 1-7 for one system.  The output is
byte-for-byte deterministic: everything is emitted in a sorted or seed order,
no timestamps, no absolute paths, no dependence on set or dict hashing.

:func:`load_variant` generates a variant that is not a preset on demand into a
cache directory keyed by its derivation hash and imports it.
"""
from __future__ import annotations

import dataclasses
import hashlib
import importlib
import importlib.util
import keyword
import os
import sys
import tempfile
from pathlib import Path
from typing import Iterable, Sequence

import jinja2
import sympy as sp
from sympy.printing.numpy import NumPyPrinter
from sympy.printing.precedence import PRECEDENCE

from . import symbols as S
from .banner import banner_text, content_hash, split_banner
from .cache import cache_folder, variant_module_name
from .features import PRESETS, Features, feature_words, variant_name
from .variants import FirstOrderSystem

GENERATOR_NAME = "derivation.codegen"
#: Bump when the generated text changes for the same system (forces regeneration).
GENERATOR_VERSION = "1.2.0"

TEMPLATE_DIR = Path(__file__).resolve().parent / "templates"


#: Names the generated function bodies use for themselves; a state or parameter
#: with one of these names gets another local name.
_RESERVED_LOCALS = frozenset({"s", "w", "p", "u", "np", "M", "out", "f", "J",
                              "_states", "_nodes", "_check_params"})

#: Prefix of the CSE temporaries (see :func:`common_subexpressions`).
CSE_PREFIX = "_x"

#: Largest |n| for which x**n is printed as a product (cheaper than np.power).
_MAX_PRODUCT_POWER = 4


# --------------------------------------------------------------------------- #
# 1. symbolic parts                                                           #
# --------------------------------------------------------------------------- #
@dataclasses.dataclass(frozen=True)
class SymbolicParts:
    """The expressions to generate, before CSE.

    Attributes
    ----------
    rhs : tuple of sympy.Expr, length N
        f(s, w; p), one expression per state.
    jac : tuple of ((int, int), sympy.Expr)
        The non-zero entries of d f / d w, row-major.
    A : tuple of ((int, int), sympy.Expr) or None
        The non-zero entries of A(s; p) (A(s, w; p) for the dynamic cable),
        row-major; None for static variants.
    A_jac : tuple of ((int, int), sympy.Expr) or None
        The non-zero entries of d(A(w) u)/dw where A depends on the state, else None.
    """

    rhs: tuple
    jac: tuple
    A: tuple | None
    A_jac: tuple | None = None


def _nonzero_entries(matrix: sp.Matrix) -> tuple:
    """((i, j), expr) for every entry of ``matrix`` that is not identically 0, row-major."""
    rows, cols = matrix.shape
    return tuple(((i, j), matrix[i, j]) for i in range(rows) for j in range(cols)
                 if matrix[i, j] != 0)


def symbolic_parts(system: FirstOrderSystem) -> SymbolicParts:
    """f, its Jacobian and A of ``system`` as explicit entry lists.

    Parameters
    ----------
    system : FirstOrderSystem
        N states; ``rhs`` of shape (N, 1); ``A`` of shape (N, N) or None.

    Returns
    -------
    SymbolicParts
    """
    n = len(system.states)
    if system.rhs.shape != (n, 1):
        raise ValueError(f"{system.name}: rhs has shape {system.rhs.shape}, expected ({n}, 1)")
    if system.A is not None and system.A.shape != (n, n):
        raise ValueError(f"{system.name}: A has shape {system.A.shape}, expected ({n}, {n})")
    rhs = tuple(system.rhs[i, 0] for i in range(n))
    jac = _nonzero_entries(system.jacobian())
    A = _nonzero_entries(system.A) if system.A is not None else None
    A_jac = _nonzero_entries(system.A_jac) if system.A_jac is not None else None
    return SymbolicParts(rhs=rhs, jac=jac, A=A, A_jac=A_jac)


# --------------------------------------------------------------------------- #
# 2. collecting terms by their node-dependent factor                          #
# --------------------------------------------------------------------------- #
def _split_term(term: sp.Expr, nodal: frozenset) -> tuple[sp.Expr, sp.Expr]:
    """(parameter-only coefficient, node-dependent factor) of one term of a sum."""
    factors = term.args if term.is_Mul else (term,)
    coeff = [f for f in factors if not f.free_symbols & nodal]
    node = [f for f in factors if f.free_symbols & nodal]
    return sp.Mul(*coeff), sp.Mul(*node)


def _collect(expr: sp.Expr, nodal: frozenset, memo: dict) -> sp.Expr:
    """``expr`` with every sum's terms merged by node-dependent factor (bottom-up)."""
    if expr.is_Atom or not expr.free_symbols & nodal:
        return expr
    if expr in memo:
        return memo[expr]
    args = tuple(_collect(a, nodal, memo) for a in expr.args)
    out = expr.func(*args) if args != expr.args else expr
    if out.is_Add:
        groups: dict[sp.Expr, list] = {}  # insertion order = canonical order of args
        for term in out.args:
            coeff, node = _split_term(term, nodal)
            groups.setdefault(node, []).append(coeff)
        if any(len(cs) > 1 for cs in groups.values()):
            out = sp.Add(*(sp.Add(*cs) * node for node, cs in groups.items()))
    memo[expr] = out
    return out


def collect_node_factors(parts: SymbolicParts, nodal: Iterable[sp.Symbol]) -> SymbolicParts:
    """Merge the terms of every sum that share a node-dependent factor.

    Parameters
    ----------
    parts : SymbolicParts
    nodal : iterable of sympy.Symbol
        The symbols that vary from node to node (the states, s and the time
        derivatives u of A_jac).

    Returns
    -------
    SymbolicParts
        Equal expressions (distributivity only), e.g. ``a*x*y + b*x*y + c`` ->
        ``(a + b)*x*y + c`` with a, b, c parameter-only.
    """
    nodal = frozenset(nodal)
    memo: dict = {}
    rhs = tuple(_collect(e, nodal, memo) for e in parts.rhs)
    jac = tuple((ij, _collect(e, nodal, memo)) for ij, e in parts.jac)
    A = tuple((ij, _collect(e, nodal, memo)) for ij, e in parts.A) if parts.A is not None else None
    A_jac = tuple((ij, _collect(e, nodal, memo)) for ij, e in parts.A_jac) if parts.A_jac is not None else None
    return SymbolicParts(rhs=rhs, jac=jac, A=A, A_jac=A_jac)


# --------------------------------------------------------------------------- #
# 3. common subexpressions                                                    #
# --------------------------------------------------------------------------- #
@dataclasses.dataclass(frozen=True)
class ReducedParts:
    """The expressions after CSE.

    Attributes
    ----------
    replacements : tuple of (sympy.Symbol, sympy.Expr)
        ``_xk = expr`` in dependency order (each uses only earlier ``_x``).
    rhs, jac, A, A_jac
        As in :class:`SymbolicParts`, rewritten in terms of the ``_x`` symbols.
    """

    replacements: tuple
    rhs: tuple
    jac: tuple
    A: tuple | None
    A_jac: tuple | None = None


def common_subexpressions(parts: SymbolicParts) -> ReducedParts:
    """One CSE over f, d f / d w and A together.

    ``optimizations=None`` skips SymPy's pre/post-processing passes: on the
    presets 'basic' took 2-6x longer (dynamic3d: 0.48 s against 0.08 s) and gave
    slightly *more* operations (324 against 322).  ``sympy.cse`` traverses in
    canonical order, so the result does not depend on hashing (checked by running
    the generator under different PYTHONHASHSEED values).

    Parameters
    ----------
    parts : SymbolicParts

    Returns
    -------
    ReducedParts
    """
    n_rhs, n_jac, n_A = len(parts.rhs), len(parts.jac), len(parts.A or ())
    a_entries = parts.A or ()
    exprs = list(parts.rhs) + [e for _, e in parts.jac] + [e for _, e in a_entries]
    exprs += [e for _, e in parts.A_jac or ()]
    replacements, reduced = sp.cse(exprs, symbols=sp.numbered_symbols(CSE_PREFIX),
                                   optimizations=None, order="canonical", list=True)
    rhs = tuple(reduced[:n_rhs])
    jac = tuple((ij, e) for (ij, _), e in zip(parts.jac, reduced[n_rhs:n_rhs + n_jac]))
    A = None
    if parts.A is not None:
        A = tuple((ij, e) for (ij, _), e in zip(parts.A, reduced[n_rhs + n_jac:n_rhs + n_jac + n_A]))
    A_jac = None
    if parts.A_jac is not None:
        A_jac = tuple((ij, e) for (ij, _), e in zip(parts.A_jac, reduced[n_rhs + n_jac + n_A:]))
    return ReducedParts(replacements=tuple(replacements), rhs=rhs, jac=jac, A=A, A_jac=A_jac)


# --------------------------------------------------------------------------- #
# 4. local names                                                              #
# --------------------------------------------------------------------------- #
def _safe_identifier(name: str, taken: set[str]) -> str:
    """``name`` if usable as a local variable, else ``name`` + ``_`` (repeated) until free."""
    if not name.isidentifier():
        raise ValueError(f"symbol name {name!r} is not a Python identifier")
    # The CSE temporaries own the names _x0, _x1, ...
    out = "v" + name if name.startswith(CSE_PREFIX) else name
    while out in _RESERVED_LOCALS or keyword.iskeyword(out) or out in taken:
        out += "_"
    return out


def local_names(system: FirstOrderSystem) -> dict[sp.Symbol, str]:
    """The local variable name of each state, each parameter and ``s`` in generated code.

    Parameters
    ----------
    system : FirstOrderSystem

    Returns
    -------
    dict
        Symbol -> identifier; states first (seed order), then parameters (sorted),
        then the time derivatives u of A_jac (seed order), where A_jac exists.
    """
    names: dict[sp.Symbol, str] = {}
    taken: set[str] = set()
    for sym in tuple(system.states) + tuple(system.params) + _rate_symbols(system):
        if sym in names:
            raise ValueError(f"{system.name}: symbol {sym} is both a state and a parameter")
        names[sym] = _safe_identifier(sym.name, taken)
        taken.add(names[sym])
    return names


def _rate_symbols(system: FirstOrderSystem) -> tuple:
    """The symbols u = w_t that ``A_jac`` reads (empty where A does not depend on the state)."""
    return system.rates if system.A_jac is not None else ()


def _independent_variable(system: FirstOrderSystem) -> set[sp.Symbol]:
    """The symbols standing for the arc length s (printed as the argument ``s``)."""
    return {S.s, sp.Symbol("s"), sp.Symbol("s", real=True)} - set(system.states) - set(system.params)


# --------------------------------------------------------------------------- #
# 5. printing and function bodies                                             #
# --------------------------------------------------------------------------- #
class RiserNumPyPrinter(NumPyPrinter):
    """NumPy printer for the generated modules.

    * states, parameters and CSE temporaries print as the local names given;
    * ``numpy.`` prints as ``np.``;
    * x**n for a small integer n prints as a product (x*x*x, 1/(x*x)): one
      multiplication per factor is several times cheaper than ``np.power``;
    * in a product or a sum, the factors (terms) that do not depend on the nodes
      (parameters, numbers) are grouped in parentheses in front, so that with
      scalar parameters they combine as scalars: ``(-EA*c)*x`` costs one array
      operation, ``-x*EA*c`` three.
    """

    def __init__(self, names: dict[sp.Symbol, str], node_symbols: frozenset = frozenset()):
        super().__init__({"fully_qualified_modules": True, "strict": True,
                          "allow_unknown_functions": False})
        self._local_names = dict(names)
        self._node_symbols = frozenset(node_symbols)

    def _module_format(self, fqn, register=True):
        out = super()._module_format(fqn, register)
        return "np." + out[len("numpy."):] if out.startswith("numpy.") else out

    def _print_Symbol(self, expr):
        try:
            return self._local_names[expr]
        except KeyError:
            raise ValueError(f"symbol {expr} is neither a state, a parameter, s nor a CSE "
                             f"temporary; the generated code could not evaluate it") from None

    def _split_by_nodes(self, args):
        """(args not depending on the nodes, args depending on them), order kept."""
        nodal = [a for a in args if a.free_symbols & self._node_symbols]
        scalar = [a for a in args if not a.free_symbols & self._node_symbols]
        return scalar, nodal

    def _print_Mul(self, expr):
        scalar, nodal = self._split_by_nodes(expr.args)
        if len(scalar) < 2 or not nodal:
            return super()._print_Mul(expr)
        factor = self._print(sp.Mul(*scalar))
        rest = self.parenthesize(sp.Mul(*nodal), PRECEDENCE["Mul"], strict=False)
        if rest.startswith("1/"):
            return f"({factor})/{rest[2:]}"
        return f"({factor})*{rest}"

    def _print_Add(self, expr, order=None):
        scalar, nodal = self._split_by_nodes(expr.args)
        if len(scalar) < 2 or not nodal:
            return super()._print_Add(expr, order=order)
        constant = self._print(sp.Add(*scalar))
        rest = self._print(sp.Add(*nodal))
        # "-x + y" after "c" reads "c - x + y": the same value, (c) + (-x) + y.
        return f"({constant}) - {rest[1:]}" if rest.startswith("-") else f"({constant}) + {rest}"

    def _print_Piecewise(self, expr):
        """Nested ``np.where`` (first true condition wins, nan where none holds):
        the same values as NumPyPrinter's ``np.select``, about five times faster
        for the two-piece switches of the load models (seabed contact, sea surface)."""
        pieces = list(expr.args)
        where = self._module_format("numpy.where")
        if pieces and pieces[-1].cond == sp.true:
            out = self._print(pieces[-1].expr)
            pieces = pieces[:-1]
        else:
            out = self._module_format("numpy.nan")
        for piece in reversed(pieces):
            out = f"{where}({self._print(piece.cond)}, {self._print(piece.expr)}, {out})"
        return out

    def _print_Pow(self, expr, rational=False):
        exp = expr.exp
        if exp.is_Integer and 2 <= abs(int(exp)) <= _MAX_PRODUCT_POWER:
            base = self.parenthesize(expr.base, PRECEDENCE["Mul"],
                                     strict=True)
            product = "*".join([base] * abs(int(exp)))
            if exp == 2:
                # x**2 is a NumPy fast path (np.square) and reads better.
                product = f"{base}**2"
            return product if exp > 0 else f"1/({product})"
        if exp == -1:
            return "1/" + self.parenthesize(expr.base, PRECEDENCE["Pow"],
                                            strict=True)
        return super()._print_Pow(expr, rational=rational)


@dataclasses.dataclass(frozen=True)
class FunctionBody:
    """What one generated function computes, already printed.

    Attributes
    ----------
    states : tuple of (str, int)
        (local name, row index in w) of each state read.
    rates : tuple of (str, int)
        (local name, row index in u) of each time derivative read (A_jac only).
    params : tuple of (str, str)
        (local name, key in p) of each parameter read.
    statements : tuple of (str, str)
        (``_xk``, code) in dependency order.
    arrays : tuple of (str, int)
        (output array name, number of leading N axes) in the order returned:
        ``("out", 1)`` is an (N, M) array, ``("out", 2)`` an (N, N, M) one.
    outputs : tuple of (str, str, str)
        (array name, index text such as ``"3, 4"``, code) of each non-zero entry.
    """

    states: tuple
    params: tuple
    statements: tuple
    arrays: tuple
    outputs: tuple
    rates: tuple = ()


def _needed_replacements(replacements: Sequence, outputs: Iterable[sp.Expr]) -> tuple:
    """The CSE replacements the ``outputs`` depend on, in the original (dependency) order."""
    temporaries = {sym for sym, _ in replacements}
    needed: set[sp.Symbol] = set()
    for e in outputs:
        needed |= e.free_symbols & temporaries
    # Replacements are topologically ordered, so one backward pass closes the set.
    for sym, expr in reversed(replacements):
        if sym in needed:
            needed |= expr.free_symbols & temporaries
    return tuple((sym, expr) for sym, expr in replacements if sym in needed)


def function_body(reduced: ReducedParts, outputs: dict[str, Sequence],
                  system: FirstOrderSystem, names: dict[sp.Symbol, str]) -> FunctionBody:
    """Print the statements of one generated function.

    Parameters
    ----------
    reduced : ReducedParts
    outputs : dict
        Output array name -> (number of leading N axes, entries): 1 for an (N, M)
        array with entries ((i,), expr), 2 for an (N, N, M) array with entries
        ((i, j), expr); only non-zero entries are listed.  Arrays are returned
        in the dict's order.
    system : FirstOrderSystem
    names : dict
        From :func:`local_names`.

    Returns
    -------
    FunctionBody
    """
    entries = [(target, index, expr) for target, (_, items) in outputs.items()
               for index, expr in items]
    replacements = _needed_replacements(reduced.replacements, [e for _, _, e in entries])
    all_names = dict(names)
    all_names.update({sym: "s" for sym in _independent_variable(system)})
    all_names.update({sym: sym.name for sym, _ in replacements})
    # Node-dependent values: states, s, the rates u, and every temporary computed from them.
    nodal = set(system.states) | _independent_variable(system) | set(_rate_symbols(system))
    for sym, expr in replacements:
        if expr.free_symbols & nodal:
            nodal.add(sym)
    printer = RiserNumPyPrinter(all_names, frozenset(nodal))

    used: set[sp.Symbol] = set()
    for _, expr in replacements:
        used |= expr.free_symbols
    for _, _, expr in entries:
        used |= expr.free_symbols
    states = tuple((names[sym], i) for i, sym in enumerate(system.states) if sym in used)
    rates = tuple((names[sym], i) for i, sym in enumerate(_rate_symbols(system)) if sym in used)
    params = tuple((names[sym], sym.name) for sym in system.params if sym in used)
    statements = tuple((sym.name, printer.doprint(expr)) for sym, expr in replacements)
    arrays = tuple((target, n_axes) for target, (n_axes, _) in outputs.items())
    printed = tuple((target, ", ".join(str(k) for k in index), printer.doprint(expr))
                    for target, index, expr in entries)
    return FunctionBody(states=states, params=params, statements=statements,
                        arrays=arrays, outputs=printed, rates=rates)


def _check_symbols(system: FirstOrderSystem, parts: SymbolicParts) -> None:
    """Refuse expressions in symbols the generated code cannot evaluate (e.g. t), and a
    state-dependent A for the rod (II.112: A = A(s)) or without its A_jac."""
    allowed = set(system.states) | set(system.params) | _independent_variable(system)
    exprs = list(parts.rhs) + [e for _, e in parts.jac] + [e for _, e in parts.A or ()]
    free = set().union(*(e.free_symbols for e in exprs)) if exprs else set()
    unknown = sorted(str(x) for x in free - allowed)
    a_jac_free = set().union(*(e.free_symbols for _, e in parts.A_jac)) if parts.A_jac else set()
    unknown += sorted(str(x) for x in a_jac_free - allowed - set(_rate_symbols(system)))
    if unknown:
        raise ValueError(f"{system.name}: expressions use symbols that are neither states, "
                         f"parameters nor s: {unknown}")
    if parts.A is not None:
        in_states = sorted(str(x) for _, e in parts.A for x in e.free_symbols & set(system.states))
        if in_states and system.features.bending:
            raise ValueError(f"{system.name}: A depends on states {sorted(set(in_states))}; "
                             f"II.112 requires A = A(s) only for the rod")
        if in_states and system.A_jac is None:
            raise ValueError(f"{system.name}: A depends on states {sorted(set(in_states))} "
                             f"but the system has no A_jac")


# --------------------------------------------------------------------------- #
# 6. rendering                                                                #
# --------------------------------------------------------------------------- #
def template_environment() -> jinja2.Environment:
    env = jinja2.Environment(loader=jinja2.FileSystemLoader(str(TEMPLATE_DIR)),
                             undefined=jinja2.StrictUndefined, keep_trailing_newline=True,
                             trim_blocks=True, lstrip_blocks=True, autoescape=False)
    env.filters["pyrepr"] = repr
    return env


def text_table(rows: Sequence[Sequence[str]], indent: str = "    ") -> list[str]:
    """Left-aligned text columns (for docstrings); trailing spaces stripped."""
    if not rows:
        return []
    widths = [max(len(r[k]) for r in rows) for k in range(len(rows[0]))]
    return [(indent + "  ".join(c.ljust(w) for c, w in zip(r, widths))).rstrip() for r in rows]


def _doc_text(text: str) -> str:
    """Text safe inside a raw triple-quoted docstring."""
    return text.replace('"""', "'''").rstrip("\\")


def _param_doc(name: str) -> tuple[str, str]:
    unit, meaning = S.PARAM_DOC.get(name, ("?", "undocumented parameter"))
    return unit, meaning


def _state_doc(name: str) -> tuple[str, str]:
    return S.STATE_DOC.get(name, ("?", "undocumented state"))


def _template_context(system: FirstOrderSystem, bodies: dict[str, FunctionBody]) -> dict:
    n = len(system.states)
    state_names = system.state_names
    param_names = system.param_names
    features = sorted(system.features.as_dict().items())
    state_rows = [(f"w[{i}]", nm, f"[{_state_doc(nm)[0]}]", _doc_text(_state_doc(nm)[1]))
                  for i, nm in enumerate(state_names)]
    param_rows = [(nm, f"[{_param_doc(nm)[0]}]", _doc_text(_param_doc(nm)[1]))
                  for nm in param_names]
    equation_rows = [(f"row {i}", f"{nm}_s", _doc_text(str(src)))
                     for i, (nm, src) in enumerate(zip(state_names, system.sources))]
    return {
        "name": system.name,
        "generator": f"{GENERATOR_NAME} {GENERATOR_VERSION}",
        "dynamic": system.A is not None,
        "a_state": system.A_jac is not None,
        "n": n,
        "states": state_names,
        "params": param_names,
        "state_docs": [(nm, _state_doc(nm)) for nm in state_names],
        "param_docs": [(nm, _param_doc(nm)) for nm in param_names],
        "param_defaults": [(nm, S.PARAM_DEFAULTS[nm]) for nm in param_names if nm in S.PARAM_DEFAULTS],
        "features": features,
        "sources": tuple(str(x) for x in system.sources),
        "derivation_hash": system.signature(),
        "state_table": text_table(state_rows),
        "param_table": text_table(param_rows),
        "feature_table": text_table([(k, repr(v)) for k, v in features]),
        "equation_table": text_table(equation_rows),
        "rhs": bodies["rhs"],
        "jac": bodies["jac"],
        "rhs_jac": bodies["rhs_jac"],
        "A": bodies.get("A"),
        "A_jac": bodies.get("A_jac"),
    }


def render_body(system: FirstOrderSystem, bodies: dict[str, FunctionBody]) -> str:
    """The module text below the banner.

    Parameters
    ----------
    system : FirstOrderSystem
    bodies : dict
        ``"rhs"``, ``"jac"``, ``"rhs_jac"`` (and ``"A"`` if dynamic, ``"A_jac"``
        if A depends on the state) -> FunctionBody.

    Returns
    -------
    str
    """
    if len(system.sources) != len(system.states):
        raise ValueError(f"{system.name}: {len(system.sources)} sources for "
                         f"{len(system.states)} states")
    text = template_environment().get_template("module.py.j2").render(**_template_context(system, bodies))
    return normalise_text(text)


def normalise_text(text: str) -> str:
    """No trailing whitespace, Unix newlines, exactly one final newline."""
    lines = [ln.rstrip() for ln in text.replace("\r\n", "\n").split("\n")]
    return "\n".join(lines).rstrip("\n") + "\n"


# --------------------------------------------------------------------------- #
# 7. banner                                                                   #
# --------------------------------------------------------------------------- #
def add_banner(body: str, derivation_hash: str) -> str:
    """Prefix ``body`` with the fixed banner lines.

    Parameters
    ----------
    body : str
        The module text below the banner.
    derivation_hash : str
        ``FirstOrderSystem.signature()`` (or the registry hash for ``__init__``).

    Returns
    -------
    str
        Banner + body.
    """
    values = {
        "generator": f"{GENERATOR_NAME} {GENERATOR_VERSION}",
        "sympy": sp.__version__,
        "derivation-hash": derivation_hash,
        "content-hash": content_hash(body),
    }
    return banner_text(values) + body


# --------------------------------------------------------------------------- #
# entry point for one system                                                  #
# --------------------------------------------------------------------------- #
def function_bodies(system: FirstOrderSystem) -> dict[str, FunctionBody]:
    """Stages 1-5 for ``system``: name -> FunctionBody of rhs, jac, rhs_jac (and A, A_jac)."""
    parts = symbolic_parts(system)
    _check_symbols(system, parts)
    parts = collect_node_factors(parts, set(system.states) | _independent_variable(system)
                                 | set(_rate_symbols(system)))
    reduced = common_subexpressions(parts)
    names = local_names(system)
    rhs_out = tuple(((i,), e) for i, e in enumerate(reduced.rhs) if e != 0)
    jac_out = tuple(reduced.jac)
    bodies = {
        "rhs": function_body(reduced, {"out": (1, rhs_out)}, system, names),
        "jac": function_body(reduced, {"out": (2, jac_out)}, system, names),
        # One pass over the union: temporaries shared by f and J are computed once.
        "rhs_jac": function_body(reduced, {"f": (1, rhs_out), "J": (2, jac_out)}, system, names),
    }
    if reduced.A is not None:
        bodies["A"] = function_body(reduced, {"out": (2, tuple(reduced.A))}, system, names)
    if reduced.A_jac is not None:
        bodies["A_jac"] = function_body(reduced, {"out": (2, tuple(reduced.A_jac))}, system, names)
    return bodies


def generate_source(system: FirstOrderSystem) -> str:
    """The full text of the generated module for ``system`` (banner included).

    Parameters
    ----------
    system : FirstOrderSystem

    Returns
    -------
    str
        Deterministic Python source.
    """
    body = render_body(system, function_bodies(system))
    return add_banner(body, system.signature())


# --------------------------------------------------------------------------- #
# deriving and writing one module
# --------------------------------------------------------------------------- #
def derive_system(features: Features, name: str) -> FirstOrderSystem:
    """``derivation.first_order.build_system`` (imported late: it is the slow part).

    A derivation that cannot be put in first-order form (an edit left a row without its own
    s-derivative, a singular system) raises ValueError naming the variant and its features.
    """
    from .first_order import build_system
    try:
        return build_system(features, name)
    except ValueError as exc:
        words = feature_words(features.as_dict())
        raise ValueError(f"variant {name} ({words}): {' '.join(str(exc).split())}") from exc


def write_text(path: Path, text: str) -> None:
    """Write atomically (temporary file + rename) with Unix newlines."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=str(path.parent), prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w", encoding="utf-8", newline="\n") as fh:
            fh.write(text)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


# --------------------------------------------------------------------------- #
# on-demand variants                                                          #
# --------------------------------------------------------------------------- #
_LOADED: dict[Features, object] = {}


def cache_dir() -> Path:
    """Where on-demand variants go: the ``variants`` folder of the cache root
    (:func:`derivation.cache.cache_root`)."""
    return cache_folder("variants")


def _import_file(module_name: str, path: Path):
    spec = importlib.util.spec_from_file_location(module_name, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    sys.modules[module_name] = module
    return module


def generator_fingerprint(root: Path | None = None) -> str:
    """sha256 of what turns a derived system into text: the generator's name and version, this
    module, the banner module and the templates (of ``root``, default this package).  Part of an
    on-demand variant's file name, so that an edit of the generator (a template's line) regenerates
    the cached variants as ``riser derive --check`` flags the committed ones."""
    root = Path(__file__).resolve().parent if root is None else Path(root)
    digest = hashlib.sha256(f"{GENERATOR_NAME} {GENERATOR_VERSION}".encode())
    for path in [root / "codegen.py", root / "banner.py", *sorted((root / "templates").glob("*.j2"))]:
        digest.update(path.name.encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()


def load_variant(features: Features, directory: Path | None = None):
    """The generated module for ``features``: a preset from ``generated/``, other
    feature sets generated on first use into a cache keyed by derivation hash and
    :func:`generator_fingerprint`.

    Parameters
    ----------
    features : Features
    directory : Path, optional
        Cache directory; default :func:`cache_dir`.

    Returns
    -------
    module
        With ``STATES``, ``PARAMS``, ``rhs``, ``jac`` (and ``A``) as in ``generated/``;
        the dynamic cable's has ``A_DEPENDS_ON_STATE = True``, ``A(s, w, p)`` and
        ``A_jac(s, w, u, p)``.
    """
    key = features.normalised()
    name = variant_name(key)
    if name in PRESETS:
        return importlib.import_module(f"generated.{name}")
    if directory is None and key in _LOADED:
        return _LOADED[key]
    directory = Path(directory) if directory is not None else cache_dir()
    system = derive_system(key, name)
    signature = system.signature()
    path = directory / f"{name}_{signature[:16]}_{generator_fingerprint()[:8]}.py"
    module_name = variant_module_name(path)
    fields, body = split_banner(path.read_text(encoding="utf-8")) if path.exists() else (None, "")
    usable = (fields is not None and fields["derivation-hash"] == signature
              and fields["content-hash"] == content_hash(body)
              and fields["generator"] == f"{GENERATOR_NAME} {GENERATOR_VERSION}")
    if not usable:
        write_text(path, generate_source(system))
        sys.modules.pop(module_name, None)
    module = sys.modules.get(module_name) or _import_file(module_name, path)
    _LOADED[key] = module
    return module
