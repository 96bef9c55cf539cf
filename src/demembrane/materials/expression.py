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

The derivatives and the compiled point kernel of a parsed formula are made by
`materials.codegen`.
"""

from __future__ import annotations

import ast
import math
import re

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
#: Names of non-smooth functions, refused (the energy must be smooth), and reserved.
NOT_SMOOTH = {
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
#: A parameter name: a letter followed by letters, digits or _.
PARAMETER_NAME = re.compile(r"[A-Za-z][A-Za-z0-9_]*\Z")


# -- parsing under a whitelist ------------------------------------------------------------
def refusal(text: str, why: str) -> InputError:
    """The one-line InputError refusing the formula `text` (shortened), saying `why`."""
    shown = text if len(text) <= 60 else text[:57] + "..."
    return InputError(f"material expression {shown!r}: {why}")


def _precheck(text: str) -> None:
    """Length, characters and bracket depth, before `ast.parse` sees the text."""
    if len(text) > MAX_LENGTH:
        raise refusal(text, f"longer than {MAX_LENGTH} characters ({len(text)})")
    for i, ch in enumerate(text):
        if ch not in _ALLOWED_CHARS:
            hint = _CHAR_HINTS.get(ch, "only letters, digits, _ + - * / ( ) . , are allowed")
            raise refusal(text, f"character {ch!r} at position {i} is not allowed ({hint})")
    depth = 0
    for ch in text:
        depth += ch == "("
        depth -= ch == ")"
        if depth > MAX_DEPTH:
            raise refusal(text, f"parentheses nested deeper than {MAX_DEPTH}")
        if depth < 0:
            raise refusal(text, "unbalanced parentheses")
    if depth:
        raise refusal(text, "unbalanced parentheses")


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
        return refusal(self.text, why)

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
        if name in self.functions or name in NOT_SMOOTH:
            raise self.fail(f"{name} is a function: call it with one argument")
        known = ", ".join(STATE + INVARIANTS + CONSTANTS)
        raise self.fail(f"unknown name {name!r}; use {known} or give it as a parameter")

    def call(self, node: ast.Call):
        func = node.func
        if not isinstance(func, ast.Name):
            raise self.fail("only calls of the named functions are allowed")
        name = func.id
        if name in NOT_SMOOTH:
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
        raise refusal(text, f"not a formula ({exc.msg})") from None
    except (ValueError, RecursionError, MemoryError):
        raise refusal(text, "not a formula (too complex to parse)") from None
    if _tree_depth(tree) > MAX_DEPTH:
        raise refusal(text, f"nested deeper than {MAX_DEPTH}")
    if _function_depth(tree) > MAX_FUNCTION_DEPTH:
        raise refusal(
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
