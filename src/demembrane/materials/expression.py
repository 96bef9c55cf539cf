"""User-defined materials from a formula (symbolic derivatives, compiled once).

A formula comes from case files, presets and web forms, so it is untrusted text.
It is never evaluated: it is parsed with Python's `ast` and accepted only if every
node is on a whitelist, and the sympy expression is built from that tree here
(no ``sympify``, ``parse_expr`` or ``eval`` on the text).  Accepted:

* the state: ``l1``, ``l2`` (principal stretches λ1, λ2) and ``phi`` (normalised
  nominal field φ, eq 13);
* the invariants of the incompressible membrane (eqs 1–2): ``I1`` = λ1² + λ2² +
  λ1⁻²λ2⁻², ``I2`` = λ1⁻² + λ2⁻² + λ1²λ2², and ``l3`` = λ3 = 1/(λ1λ2);
* the declared parameter names, and the constant ``pi``;
* integer and decimal literals (finite, |value| ≤ 1e300);
* ``+``, ``-``, ``*``, ``/``, ``**`` and unary ``-``/``+``, and parentheses; a
  numeric exponent must satisfy |exponent| ≤ `MAX_EXPONENT`;
* one-argument calls of the functions in `FUNCTIONS` (exp, log, sqrt, the
  trigonometric and hyperbolic functions and their inverses), nested at most
  `MAX_FUNCTION_DEPTH` deep (counting powers with a non-literal exponent).

Numeric sub-expressions are kept within ±`MAX_LITERAL` and real: constant
function values and non-integer constant powers are evaluated in floating point,
so no constant can grow without bound while the formula is built.

Everything else (attribute access, subscripts, names starting with ``_``, lambda,
comprehensions, other calls, keyword arguments, strings, lists, comparisons,
boolean operators, conditional expressions, complex numbers, ``Abs``, ``Max``,
``I``, …) is refused with a one-line `InputError`.  Text longer than
`MAX_LENGTH` characters, with characters outside a small ASCII set, or nested
deeper than `MAX_DEPTH` is refused before it is parsed.

The first and second derivatives in λ1, λ2 are taken symbolically, common
subexpressions are shared, and the result is written as a numba kernel with the
same signature as the built-in ones.  The generated module lives in a cache
folder keyed by a hash of the generated source, so numba's own cache makes the
compilation a one-off per formula and machine.
"""

from __future__ import annotations

import ast
import hashlib
import importlib.util
import keyword
import math
import os
import re
import stat
import sys
import tempfile
from pathlib import Path

import numpy as np

from ..errors import InputError

#: The state variables of a formula.
STATE = ("l1", "l2", "phi")
#: Invariant names a formula may use (eqs 1–2, λ3 = 1/(λ1λ2)).
INVARIANTS = ("I1", "I2", "l3")
#: The functions a formula may call, each with one argument.
FUNCTIONS = (
    "exp",
    "log",
    "sqrt",
    "sin",
    "cos",
    "tan",
    "asin",
    "acos",
    "atan",
    "sinh",
    "cosh",
    "tanh",
    "asinh",
    "acosh",
    "atanh",
)
#: Named constants a formula may use.
CONSTANTS = ("pi",)
#: Longest accepted formula, in characters.
MAX_LENGTH = 2000
#: Deepest accepted nesting (parentheses, and operators in the parsed tree; a chain
#: of sums or of products counts as one level).
MAX_DEPTH = 50
#: Largest accepted |numeric exponent|.
MAX_EXPONENT = 100
#: Largest accepted |numeric literal|.
MAX_LITERAL = 1e300
#: Deepest accepted nesting of function calls and powers with a non-literal exponent
#: (each level multiplies the size of the derivatives, hence the compile time).
MAX_FUNCTION_DEPTH = 8
#: Largest accepted generated kernel, in operations after common subexpressions.
MAX_OPERATIONS = 5000

_ALLOWED_CHARS = frozenset(
    "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_ +-*/().,\t"
)
_CHAR_HINTS = {
    "^": "use ** for powers",
    "−": "use the ASCII minus sign -",
    "×": "use * for products",
    "[": "lists and subscripts are not allowed",
    "{": "sets and dicts are not allowed",
    "'": "strings are not allowed",
    '"': "strings are not allowed",
    "=": "assignments, comparisons and keyword arguments are not allowed",
    "<": "comparisons are not allowed",
    ">": "comparisons are not allowed",
    ":": "lambda, slices and := are not allowed",
    "#": "comments are not allowed",
    "\n": "the formula must be one line",
    ";": "the formula must be one expression",
}
_NOT_SMOOTH = {
    "Abs",
    "abs",
    "Max",
    "Min",
    "max",
    "min",
    "sign",
    "Heaviside",
    "Piecewise",
    "floor",
    "ceiling",
    "re",
    "im",
}
_NAME = re.compile(r"[A-Za-z][A-Za-z0-9_]*\Z")


def _cache_dir() -> Path:
    base = os.environ.get("DEMEMBRANE_CACHE") or os.environ.get("XDG_CACHE_HOME")
    root = Path(base) if base else Path.home() / ".cache"
    path = root / "demembrane" / "materials"
    try:
        path.mkdir(parents=True, exist_ok=True)
        probe = path / ".probe"
        probe.write_text("")
        probe.unlink()
    except OSError:
        path = _private_temp_dir()
    return path


def _private_temp_dir() -> Path:
    """A per-user folder in the temporary directory, mode 0700 (the code there is executed)."""
    uid = os.getuid() if hasattr(os, "getuid") else 0
    path = Path(tempfile.gettempdir()) / f"demembrane-materials-{uid}"
    path.mkdir(mode=0o700, exist_ok=True)
    st = path.lstat()
    if (
        not stat.S_ISDIR(st.st_mode)
        or (hasattr(os, "getuid") and st.st_uid != uid)
        or st.st_mode & 0o022
    ):
        raise InputError(
            f"the material cache {path} is not a private folder; set DEMEMBRANE_CACHE "
            "to a folder of your own"
        )
    return path


_TEMPLATE = '''"""Generated by demembrane from a material formula. Do not edit."""
# W = {canonical}
import math
import numba as nb
import numpy as np


@nb.njit(cache=True, error_model="numpy")
def hat_points(params, l1v, l2v, phi, out):
{unpack}    for k in range(l1v.size):
        l1 = l1v[k]
        l2 = l2v[k]
        if not (l1 > 0.0 and l2 > 0.0):
            out[k, 0] = np.inf
            for j in range(1, 6):
                out[k, j] = np.nan
            continue
{body}        for j in range(6):
            if not np.isfinite(out[k, j]):
                out[k, 0] = np.inf
                for i in range(1, 6):
                    out[k, i] = np.nan
                break


@nb.njit(cache=True, error_model="numpy")
def displacement(params, l1v, l2v, phi, out):
{unpack}    for k in range(l1v.size):
        l1 = l1v[k]
        l2 = l2v[k]
{dbody}
'''


def _indent(lines, n):
    return "".join(" " * n + line + "\n" for line in lines)


# -- parsing under a whitelist ------------------------------------------------------------
def _reject(text: str, why: str) -> InputError:
    shown = text if len(text) <= 60 else text[:57] + "..."
    return InputError(f"material expression {shown!r}: {why}")


def _precheck(text: str) -> None:
    """Length, characters and bracket depth, before `ast.parse` sees the text."""
    if len(text) > MAX_LENGTH:
        raise _reject(text, f"longer than {MAX_LENGTH} characters ({len(text)})")
    for i, ch in enumerate(text):
        if ch not in _ALLOWED_CHARS:
            hint = _CHAR_HINTS.get(ch, "only letters, digits, _ + - * / ( ) . , are allowed")
            raise _reject(text, f"character {ch!r} at position {i} is not allowed ({hint})")
    depth = 0
    for ch in text:
        depth += ch == "("
        depth -= ch == ")"
        if depth > MAX_DEPTH:
            raise _reject(text, f"parentheses nested deeper than {MAX_DEPTH}")
        if depth < 0:
            raise _reject(text, "unbalanced parentheses")
    if depth:
        raise _reject(text, "unbalanced parentheses")


_CHAIN = {ast.Add: 0, ast.Sub: 0, ast.Mult: 1, ast.Div: 1}


def _chain_class(node):
    if isinstance(node, ast.BinOp):
        return _CHAIN.get(type(node.op))
    return None


def _tree_depth(tree: ast.AST) -> int:
    """Nesting depth of the parsed tree, iteratively (a +/− or */÷ chain is one level)."""
    deepest = 0
    stack = [(tree, 0)]
    while stack:
        node, d = stack.pop()
        deepest = max(deepest, d)
        if deepest > MAX_DEPTH:
            return deepest
        cls = _chain_class(node)
        for child in ast.iter_child_nodes(node):
            same = cls is not None and _chain_class(child) == cls and child is node.left
            stack.append((child, d if same else d + 1))
    return deepest


_NODE_WORDS = {
    ast.Attribute: "attribute access",
    ast.Subscript: "subscripts",
    ast.Lambda: "lambda",
    ast.ListComp: "comprehensions",
    ast.SetComp: "comprehensions",
    ast.DictComp: "comprehensions",
    ast.GeneratorExp: "generator expressions",
    ast.List: "lists",
    ast.Tuple: "tuples",
    ast.Set: "sets",
    ast.Dict: "dicts",
    ast.Compare: "comparisons",
    ast.BoolOp: "boolean operators",
    ast.IfExp: "conditional expressions",
    ast.JoinedStr: "f-strings",
    ast.Starred: "starred arguments",
    ast.NamedExpr: "assignments (:=)",
    ast.Await: "await",
    ast.Yield: "yield",
    ast.Slice: "slices",
}


class _Builder:
    """Builds the sympy expression of a whitelisted tree."""

    def __init__(self, text: str, symbols: dict):
        import sympy as sp

        self.sp = sp
        self.text = text
        self.symbols = symbols
        self.functions = {name: getattr(sp, name) for name in FUNCTIONS}

    def fail(self, why: str) -> InputError:
        return _reject(self.text, why)

    def build(self, node):
        if isinstance(node, ast.Expression):
            return self.build(node.body)
        if isinstance(node, ast.BinOp) and _chain_class(node) is not None:
            # fold a left-nested chain of sums (or of products) without recursion
            cls = _chain_class(node)
            ops = []
            while _chain_class(node) == cls:
                ops.append((type(node.op), node.right))
                node = node.left
            value = self.build(node)
            for op, right in reversed(ops):
                rhs = self.build(right)
                if op is ast.Add:
                    value = value + rhs
                elif op is ast.Sub:
                    value = value - rhs
                elif op is ast.Mult:
                    value = value * rhs
                else:
                    if rhs == 0:
                        raise self.fail("division by zero")
                    value = value / rhs
                value = self.bounded(value)
            return value
        if isinstance(node, ast.BinOp):
            if not isinstance(node.op, ast.Pow):
                op = {ast.FloorDiv: "//", ast.Mod: "%", ast.MatMult: "@"}.get(type(node.op))
                raise self.fail(f"the operator {op or type(node.op).__name__} is not allowed")
            return self.power(self.build(node.left), self.build(node.right))
        if isinstance(node, ast.UnaryOp):
            if isinstance(node.op, ast.USub):
                return -self.build(node.operand)
            if isinstance(node.op, ast.UAdd):
                return self.build(node.operand)
            raise self.fail("only unary - and + are allowed")
        if isinstance(node, ast.Constant):
            return self.constant(node.value)
        if isinstance(node, ast.Name):
            return self.name(node.id)
        if isinstance(node, ast.Call):
            return self.call(node)
        what = _NODE_WORDS.get(type(node), type(node).__name__)
        raise self.fail(f"not allowed in a formula: {what}")

    def constant(self, value):
        sp = self.sp
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            if isinstance(value, complex):
                raise self.fail("complex numbers are not allowed (the energy must be real)")
            raise self.fail(f"the literal {value!r} is not allowed (numbers only)")
        if not (np.isfinite(float(value)) if isinstance(value, float) else True):
            raise self.fail("non-finite literals are not allowed")
        if abs(value) > MAX_LITERAL:
            raise self.fail(f"numbers must satisfy |value| ≤ {MAX_LITERAL:g}")
        return sp.Integer(value) if isinstance(value, int) else sp.Float(value)

    def name(self, name: str):
        if name in self.symbols:
            return self.symbols[name]
        if name.startswith("_"):
            raise self.fail(f"names starting with _ are not allowed ({name})")
        if name in ("I", "j", "J", "E", "oo", "zoo", "nan"):
            raise self.fail(
                f"{name} is not a known name (no imaginary unit or sympy constants; "
                "the energy must be real); give it as a parameter if it is one"
            )
        if name in self.functions or name in _NOT_SMOOTH:
            raise self.fail(f"{name} is a function: call it with one argument")
        known = ", ".join(STATE + INVARIANTS + CONSTANTS)
        raise self.fail(f"unknown name {name!r}; use {known} or give it as a parameter")

    def call(self, node: ast.Call):
        func = node.func
        if not isinstance(func, ast.Name):
            raise self.fail("only calls of the named functions are allowed")
        name = func.id
        if name in _NOT_SMOOTH:
            raise self.fail(
                f"{name} is not allowed (the energy must be smooth); "
                f"the functions are {', '.join(FUNCTIONS)}"
            )
        if name not in self.functions:
            raise self.fail(
                f"calling {name!r} is not allowed; the functions are {', '.join(FUNCTIONS)}"
            )
        if node.keywords:
            raise self.fail(f"keyword arguments are not allowed ({name})")
        if len(node.args) != 1 or isinstance(node.args[0], ast.Starred):
            raise self.fail(f"{name} takes exactly one argument")
        arg = self.build(node.args[0])
        if not arg.free_symbols:
            x = self.real_value(arg)
            return self.fold(lambda: getattr(math, name)(x))
        return self.functions[name](arg)

    def power(self, base, exponent):
        if not exponent.free_symbols:
            e = self.real_value(exponent)
            if abs(e) > MAX_EXPONENT:
                raise self.fail(f"numeric exponents must satisfy |exponent| ≤ {MAX_EXPONENT}")
            if not base.free_symbols:
                b = self.real_value(base)
                if b != 0 and abs(e * math.log10(abs(b))) > 300:
                    raise self.fail("a numeric power overflows (beyond 1e±300)")
                if base.is_Rational and exponent.is_Integer:
                    return self.bounded(base**exponent)  # exact, e.g. 2**-1 = 1/2
                return self.fold(lambda: b**e)
        elif not base.free_symbols and abs(self.real_value(base)) > 1e6:
            raise self.fail("a large number raised to a symbolic power is not allowed")
        return base**exponent

    def real_value(self, value) -> float:
        """The float value of a numeric (symbol-free) sub-expression, bounded."""
        try:
            v = complex(value.evalf(17))
        except (TypeError, ValueError, OverflowError):
            raise self.fail("a numeric sub-expression is not a finite real number") from None
        if v.imag != 0 or not math.isfinite(v.real) or abs(v.real) > MAX_LITERAL:
            raise self.fail(
                f"a numeric sub-expression is not a real number with |value| ≤ {MAX_LITERAL:g}"
            )
        return v.real

    def bounded(self, value):
        """`value`, refused if it is numeric and beyond ±`MAX_LITERAL` (no huge constants)."""
        if not value.free_symbols:
            self.real_value(value)
        return value

    def fold(self, compute):
        """A numeric sub-expression evaluated in floating point, so constants never grow."""
        try:
            v = compute()
        except (ValueError, OverflowError, ZeroDivisionError):
            raise self.fail("a numeric sub-expression is not a finite real number") from None
        if isinstance(v, complex) or not math.isfinite(v) or abs(v) > MAX_LITERAL:
            raise self.fail("a numeric sub-expression is not a finite real number")
        return self.sp.Float(v)


def parse_formula(text: str, symbols: dict):
    """The sympy expression of a formula, built from its whitelisted syntax tree.

    Parameters
    ----------
    text : str
        The formula (see the module docstring for what is accepted).
    symbols : dict
        Name -> sympy expression of every name the formula may use.

    Raises `InputError` (one line) for anything outside the whitelist.
    """
    _precheck(text)
    try:
        tree = ast.parse(text.strip(), mode="eval")
    except SyntaxError as exc:
        raise _reject(text, f"not a formula ({exc.msg})") from None
    except (ValueError, RecursionError, MemoryError):
        raise _reject(text, "not a formula (too complex to parse)") from None
    if _tree_depth(tree) > MAX_DEPTH:
        raise _reject(text, f"nested deeper than {MAX_DEPTH}")
    if _function_depth(tree) > MAX_FUNCTION_DEPTH:
        raise _reject(
            text,
            f"function calls and symbolic powers nested deeper than {MAX_FUNCTION_DEPTH}",
        )
    return _Builder(text, symbols).build(tree)


def _literal(node) -> bool:
    while isinstance(node, ast.UnaryOp):
        node = node.operand
    return isinstance(node, ast.Constant)


def _function_depth(tree: ast.AST) -> int:
    """Most calls and non-literal powers on one root-to-leaf path, iteratively."""
    deepest = 0
    stack = [(tree, 0)]
    while stack:
        node, d = stack.pop()
        if isinstance(node, ast.Call) or (
            isinstance(node, ast.BinOp)
            and isinstance(node.op, ast.Pow)
            and not _literal(node.right)
        ):
            d += 1
        deepest = max(deepest, d)
        stack.extend((child, d) for child in ast.iter_child_nodes(node))
    return deepest


# -- code generation ------------------------------------------------------------------------
def _float_powers(code: str) -> str:
    """Negative integer exponents written as floats: numba raises ZeroDivisionError for
    0.0**(-3) under any error model, while 0.0**(-3.0) gives inf (the state is then marked
    outside the domain, as every other non-finite value is)."""
    return re.sub(r"\*\*\(-(\d+)\)", r"**(-\1.0)", code)


def _generate(expr_text: str, names: list[str]):
    import sympy as sp
    from sympy.printing.pycode import PythonCodePrinter

    l1, l2, phi = sp.symbols(STATE, positive=True)
    # parameters are printed as _p0, _p1, …: no user name reaches the generated code
    psyms = [sp.Symbol(f"_p{i}", real=True) for i in range(len(names))]
    local = {"l1": l1, "l2": l2, "phi": phi, "pi": sp.pi}
    local["I1"] = l1**2 + l2**2 + 1 / (l1**2 * l2**2)
    local["I2"] = 1 / l1**2 + 1 / l2**2 + l1**2 * l2**2
    local["l3"] = 1 / (l1 * l2)
    local.update(zip(names, psyms))
    W = parse_formula(expr_text, local)
    if not isinstance(W, sp.Expr):
        raise _reject(expr_text, "not a scalar expression")
    if phi not in W.free_symbols:
        W = W - phi**2 * l1**2 * l2**2 / 2  # ideal dielectric, eq (14) transformed
    d1, d2 = sp.diff(W, l1), sp.diff(W, l2)
    exprs = [W, d1, d2, sp.diff(d1, l1), sp.diff(d1, l2), sp.diff(d2, l2)]
    dexpr = -sp.diff(W, phi)
    for e in [*exprs, dexpr]:
        if e.has(sp.I):
            raise _reject(expr_text, "the energy is not real for positive stretches")
        if e.has(sp.zoo, sp.nan, sp.oo, -sp.oo):
            raise _reject(expr_text, "the energy or its derivatives are infinite or undefined")
    printer = PythonCodePrinter({"fully_qualified_modules": True})

    def body(exprs, target):
        subs, reduced = sp.cse(exprs, symbols=sp.numbered_symbols("_t"))
        ops = sum(sp.count_ops(e) for _, e in subs) + sum(sp.count_ops(e) for e in reduced)
        if ops > MAX_OPERATIONS:
            raise _reject(
                expr_text,
                f"its derivatives are too large to compile ({ops} operations, "
                f"at most {MAX_OPERATIONS})",
            )
        lines = [f"{s} = {_float_powers(printer.doprint(e))}" for s, e in subs]
        lines += [target(j, _float_powers(printer.doprint(e))) for j, e in enumerate(reduced)]
        return lines

    canonical = " ".join(str(W.subs(dict(zip(psyms, map(sp.Symbol, names))))).split())
    if not re.fullmatch(r"[\w +\-*/().,]*", canonical):  # a comment line: keep it one
        canonical = "(not shown)"
    unpack = _indent([f"_p{i} = params[{i}]" for i in range(len(names))], 4)
    return _TEMPLATE.format(
        canonical=canonical[:2000],
        unpack=unpack,
        body=_indent(body(exprs, lambda j, e: f"out[k, {j}] = {e}"), 8),
        dbody=_indent(body([dexpr], lambda j, e: f"out[k] = {e}"), 8),
    )


def _load(src: str):
    key = hashlib.sha256(src.encode()).hexdigest()[:16]
    modname = f"demembrane_user_material_{key}"
    if modname in sys.modules:
        return sys.modules[modname]
    path = _cache_dir() / f"material_{key}.py"
    try:
        current = path.read_text() if path.exists() else None
    except (OSError, UnicodeDecodeError):
        current = None
    if current != src:  # absent, or not what we generated: (re)write it
        tmp = path.with_suffix(f".{os.getpid()}.tmp")
        tmp.write_text(src)
        os.replace(tmp, path)
    spec = importlib.util.spec_from_file_location(modname, path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    sys.modules[modname] = mod
    return mod


def _check_params(params: dict) -> dict:
    """Parameter names (identifiers, not reserved) and values (finite numbers)."""
    reserved = set(STATE) | set(INVARIANTS) | set(FUNCTIONS) | set(CONSTANTS) | _NOT_SMOOTH
    out = {}
    for name, value in params.items():
        if not (isinstance(name, str) and _NAME.match(name)) or keyword.iskeyword(name):
            raise InputError(
                f"material parameter name {name!r} must be a letter followed by letters, "
                "digits or _"
            )
        if name in reserved:
            raise InputError(f"material parameter name {name!r} is reserved")
        if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, float, np.number)):
            raise InputError(f"material parameter {name} must be a number, got {value!r}")
        v = float(value)
        if not np.isfinite(v):
            raise InputError(f"material parameter {name} must be finite, got {value!r}")
        out[name] = v
    return out


def material_from_expression(expression: str, params: dict):
    """See `Material.from_expression`."""
    from .base import Material

    if not isinstance(expression, str) or not expression.strip():
        raise InputError("material expression must be a non-empty string")
    values = _check_params(params)
    names = sorted(values)
    mod = _load(_generate(expression, names))
    p = np.array([values[n] for n in names] or [0.0])

    def evaluate_into(l1, l2, phi, out, _m=mod, _p=p):
        _m.hat_points(_p, l1, l2, phi, out)

    def displacement_fn(l1, l2, phi, _m=mod, _p=p):
        a = np.ascontiguousarray(l1, float).ravel()
        b = np.ascontiguousarray(l2, float).ravel()
        out = np.empty(a.size)
        _m.displacement(_p, a, b, phi, out)
        return out.reshape(np.shape(l1))

    mat = Material("expression", {n: values[n] for n in names}, evaluate_into, displacement_fn)
    object.__setattr__(mat, "expression", expression)
    _check_symmetric(mat, expression)
    _check_reference_state(mat, expression)
    return mat


#: Accepted range of the small-strain shear modulus of a formula, in units of μ.  The
#: formula is W/μ, so a correct one has modulus 1; a factor of 1000 either way is taken
#: as a formula written in other units (its results would not be in units of μ).
MODULUS_RANGE = (1e-3, 1e3)


def _check_reference_state(mat, expression: str) -> None:
    """The unloaded state λ1 = λ2 = 1, φ = 0 must be a stable, stress-free reference.

    Ŵ and its derivatives finite and real there; nominal stresses zero (to 1e-8 of
    the moduli); and the in-plane moduli positive definite with a small-strain shear
    modulus μ_f = (c11 + c12)/6 in `MODULUS_RANGE` (for every isotropic incompressible
    material c11 = 4μ and c12 = 2μ there: the neo-Hookean W/μ gives exactly 1).
    """
    out = mat.evaluate_raw(np.ones(1), np.ones(1), 0.0)[0]
    if not np.all(np.isfinite(out)):
        raise _reject(
            expression,
            "the energy or its derivatives are not finite and real at the unloaded state "
            "l1 = l2 = 1, phi = 0",
        )
    _, s1, s2, c11, c12, c22 = out
    mu = (c11 + c12) / 6.0
    if not (c11 > abs(c12) and c22 > abs(c12) and mu > 0):
        raise _reject(
            expression,
            # + 0.0: no "-0" for a zero modulus
            f"its small-strain moduli at l1 = l2 = 1 are not positive definite (c11 = "
            f"{c11 + 0.0:.6g}, c12 = {c12 + 0.0:.6g}): the unloaded membrane would have no "
            "stiffness",
        )
    if max(abs(s1), abs(s2)) > 1e-8 * max(c11, 1.0):
        raise _reject(
            expression,
            f"the unloaded state l1 = l2 = 1 is not stress-free (s1 = {s1:.6g}): W must have "
            "zero slope there (e.g. write I1 - 3, not I1 + l1)",
        )
    lo, hi = MODULUS_RANGE
    if not lo <= mu <= hi:
        raise _reject(
            expression,
            f"its small-strain shear modulus is {mu:.6g} in units of mu, outside [{lo:g}, {hi:g}]: "
            "the formula is W/mu (modulus 1), e.g. (I1 - 3)/2 for neo-Hookean",
        )


def _check_symmetric(mat, expression: str) -> None:
    """Reject a W that is not symmetric in λ1, λ2 (an anisotropic membrane)."""
    rng = np.random.default_rng(0)
    a = rng.uniform(0.8, 3.0, 8)
    b = rng.uniform(0.8, 3.0, 8)
    w_ab = mat.evaluate_raw(a, b, 0.1)[:, 0]
    w_ba = mat.evaluate_raw(b, a, 0.1)[:, 0]
    if not np.allclose(w_ab, w_ba, rtol=1e-10, atol=1e-12, equal_nan=True):
        raise InputError(
            f"material expression {expression!r} must be symmetric in l1 and l2 (isotropic)"
        )
