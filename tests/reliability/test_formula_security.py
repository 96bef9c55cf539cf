"""Issue 13, class 10: a material formula is untrusted text. It is parsed under a whitelist,
never evaluated; everything outside the whitelist is refused with a one-line InputError,
without side effects. Valid formulas still reproduce the built-in materials."""

import ast
import builtins
import os
import subprocess

import numpy as np
import pytest

import demembrane as dm
from demembrane.errors import InputError
from demembrane.materials import expression

HOSTILE = [
    # code execution through eval-like parsing
    "__import__('os').system('echo PWNED')",
    "__import__",
    "__builtins__",
    "().__class__",
    "().__class__.__bases__[0].__subclasses__()",
    "l1.__class__.__mro__",
    "l1.real",
    "pi.evalf()",
    "open('/etc/passwd')",
    "exec('print(1)')",
    "eval('1')",
    "getattr(l1, 'real')",
    "globals()",
    "sympify('l1')",
    "Symbol('x')",
    "lambda: 1",
    "lambda x: x",
    "(x for x in l1)",
    "[x for x in (l1, l2)]",
    "[1,2]",
    "(l1, l2)",
    "{l1: l2}",
    '"a"',
    "b'a'",
    "f'{l1}'",
    "l1 if l1 else l2",
    "l1 and l2",
    "not l1",
    "l1 < l2",
    "l1 == l2",
    "(y := l1)",
    "*l1",
    "l1[0]",
    "exp(x=l1)",
    "exp(*(l1,))",
    "exp(l1, l2)",
    "l1 // l2",
    "l1 % l2",
    "l1 @ l2",
    "~l1",
    "l1 ^ 2",
    "l1; l2",
    "l1 # comment",
    "l1\n+ l2",
    "...",
    "None",
    "True",
    "ｌ1",  # full-width letters: Python would normalise them to l1
    "l1 − l2",  # a Unicode minus
    # non-smooth, complex or undefined
    "Abs(l1)",
    "abs(l1)",
    "Max(l1, l2)",
    "Min(l1, l2)",
    "sign(l1)",
    "I*l1",
    "1j*l1",
    "sqrt(-1)*l1",
    "(-8)**(1/3)*l1",
    "l1/0",
    "nan*l1",
    "oo*l1",
    "zoo",
    "1e999*l1",
    # huge constants and exponents
    "l1**1000",
    "l1**-101",
    "l1**(10**10**10)",
    "9**99**99",
    "((9**99)**99)**99",
    "2**(10**6)*l1",
    "exp(exp(exp(exp(100))))",
    "exp(1000)*l1",
    "pi**pi**pi**pi",
    "1" * 400 + "*l1",
    # too long or too deep
    "l1+" * 700 + "l1",
    "(" * 60 + "l1" + ")" * 60,
    "-" * 1500 + "l1",
    "l1" + "**l1" * 60,
    "exp(" * 12 + "I1" + ")" * 12,
    "(l1*l2)" + "**(l1*l2)" * 10,
    # not formulas
    "",
    "   ",
    "l1 +* l2",
    "(l1",
    "l1)",
    "unknown_name*l1",
]


@pytest.mark.parametrize("text", HOSTILE)
def test_hostile_formulas_are_refused(text):
    with pytest.raises(InputError) as err:
        dm.Material.from_expression(text)
    message = str(err.value)
    assert "\n" not in message and len(message) < 400


def test_corpus_is_large_enough():
    assert len(HOSTILE) >= 30


@pytest.fixture
def no_evaluation(monkeypatch):
    """Record calls of eval, exec, compile (to code), os.system, os.popen, subprocess.Popen
    and imports of os-like modules."""
    calls = []

    def recorder(name, original):
        def wrapped(*args, **kwargs):
            if name not in ("eval", "exec") or isinstance(args[0], (str, bytes)):
                calls.append((name, args[:1]))  # (an import execs code objects: harmless)
            return original(*args, **kwargs)

        return wrapped

    real_compile = builtins.compile

    def compile_to_code(source, filename, mode, flags=0, *args, **kwargs):
        if not flags & ast.PyCF_ONLY_AST:  # ast.parse compiles to a tree only: harmless
            calls.append(("compile", source))
        return real_compile(source, filename, mode, flags, *args, **kwargs)

    monkeypatch.setattr(builtins, "compile", compile_to_code)
    for mod, name in [
        (builtins, "eval"),
        (builtins, "exec"),
        (os, "system"),
        (os, "popen"),
        (subprocess, "Popen"),
    ]:
        monkeypatch.setattr(mod, name, recorder(name, getattr(mod, name)))
    real_import = builtins.__import__

    def guarded_import(name, *args, **kwargs):
        if name.split(".")[0] in {"os", "subprocess", "shutil", "pathlib", "socket", "ctypes"}:
            calls.append(("import", name))
        return real_import(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", guarded_import)
    return calls


def _marker_formulas(marker):
    m = str(marker)
    return [
        f"__import__('pathlib').Path('{m}').touch()",
        f"open('{m}', 'w').write('x')",
        f"exec(\"open('{m}', 'w')\")",
        f"eval(\"__import__('os').system('touch {m}')\")",
        f"__import__('os').system('touch {m}')",
        f"__import__('subprocess').call(['touch', '{m}'])",
        f"l1 + (lambda: open('{m}', 'w'))()",
        f"[open('{m}', 'w') for _ in (1,)]",
        f"().__class__.__base__.__subclasses__() or open('{m}', 'w')",
        f"l1 if open('{m}', 'w') else l2",
    ]


@pytest.mark.parametrize("k", range(10))
def test_refusal_has_no_side_effect(tmp_path, no_evaluation, k):
    marker = tmp_path / "PWNED"
    text = _marker_formulas(marker)[k]
    with pytest.raises(InputError):
        dm.Material.from_expression(text)
    assert not marker.exists()
    assert no_evaluation == []


@pytest.mark.parametrize(
    "formula",
    [
        "(l1**2 + l2**2 + l1**-2*l2**-2 - 3)/2 + c*(l1**-2 + l2**-2 + l1**2*l2**2)",
        "-jm/2*log(1 - (I1 - 3)/jm) + c*I2",
    ],
)
def test_valid_formulas_never_evaluate_text(no_evaluation, formula):
    """Building a valid formula's sympy expression calls no eval/exec on the text."""
    import sympy as sp

    l1, l2, phi = sp.symbols("l1 l2 phi", positive=True)
    names = {
        "l1": l1,
        "l2": l2,
        "phi": phi,
        "I1": l1**2 + l2**2 + 1 / (l1 * l2) ** 2,
        "I2": l1**-2 + l2**-2 + (l1 * l2) ** 2,
        "c": sp.Symbol("c"),
        "jm": sp.Symbol("jm"),
    }
    W = expression.parse_formula(formula, names)
    assert W.free_symbols <= set(names.values())
    assert no_evaluation == []


ALPHA = 0.3
VALID = {
    "neo-hookean": ("(l1**2 + l2**2 + l1**-2*l2**-2 - 3)/2", {}, dm.neo_hookean()),
    "neo-hookean (I1)": ("(I1 - 3)/2", {}, dm.neo_hookean()),
    "gent": ("-jm/2*log(1 - (I1 - 3)/jm)", {"jm": 20.0}, dm.gent(20.0)),
    "gent (stretches)": (
        "-jm/2*log(1-(l1**2+l2**2+l1**-2*l2**-2-3)/jm)",
        {"jm": 97.2},
        dm.gent(97.2),
    ),
    "mooney-rivlin": (
        "(1 - a)/2*(I1 - 3) + a/2*(I2 - 3)",
        {"a": ALPHA},
        dm.mooney_rivlin(ALPHA),
    ),
    "mooney-rivlin (l3)": (
        "(1 - a)/2*(l1**2 + l2**2 + l3**2 - 3) + a/2*(l1**-2 + l2**-2 + l3**-2 - 3)",
        {"a": ALPHA},
        dm.mooney_rivlin(ALPHA),
    ),
    "neo-hookean with phi": ("(I1 - 3)/2 - phi**2*(l1*l2)**2/2", {}, dm.neo_hookean()),
}


@pytest.mark.parametrize("name", VALID)
@pytest.mark.parametrize("phi", [0.0, 0.08])
def test_valid_formulas_reproduce_the_builtins(name, phi):
    text, params, builtin = VALID[name]
    user = dm.Material.from_expression(text, **params)
    rng = np.random.default_rng(3)
    a, b = rng.uniform(0.6, 3.0, 30), rng.uniform(0.6, 3.0, 30)
    # the same energy in another algebraic form: round-off of a few ulps, amplified by
    # the cancellations of the second derivatives at large stretches
    np.testing.assert_allclose(
        user.evaluate_raw(a, b, phi), builtin.evaluate_raw(a, b, phi), rtol=1e-11, atol=1e-11
    )
    np.testing.assert_array_equal(user.admissible(a, b, phi), builtin.admissible(a, b, phi))


@pytest.mark.parametrize(
    "params, match",
    [
        ({"jm": float("nan")}, "finite"),
        ({"jm": float("inf")}, "finite"),
        ({"jm": "3"}, "number"),
        ({"jm": True}, "number"),
        ({"jm": None}, "number"),
        ({"jm": [3.0]}, "number"),
        ({"jm": 3.0, "l1": 2.0}, "reserved"),
        ({"jm": 3.0, "exp": 2.0}, "reserved"),
        ({"jm": 3.0, "I1": 2.0}, "reserved"),
        ({"jm": 3.0, "_x": 1.0}, "letter"),
        ({"jm": 3.0, "lambda": 1.0}, "letter"),
    ],
)
def test_parameters_are_checked(params, match):
    with pytest.raises(InputError, match=match):
        dm.Material.from_expression("-jm/2*log(1 - (I1 - 3)/jm)", **params)


@pytest.mark.parametrize(
    "text, match",
    [
        ("Abs(l1)", "smooth"),
        ("Max(l1, l2)", "smooth"),
        ("I*l1", "imaginary"),
        ("1j*l1", "complex"),
        ("[1, 2]", "lists"),
        ("l1**200", "exponent"),
        ("l1^2", r"use \*\* for powers"),
        ("exp(l1)*foo", "unknown name 'foo'"),
        ("sqrt(l1 - 10) + l2", "unloaded state"),
        ("log(1 - I1)", "unloaded state"),
    ],
)
def test_refusals_say_why(text, match):
    with pytest.raises(InputError, match=match):
        dm.Material.from_expression(text)


def test_generated_module_holds_no_user_text(tmp_path, monkeypatch):
    """The formula's text never reaches the generated source (only the sympy form does), and
    parameter names are replaced by _p0, _p1, …"""
    monkeypatch.setenv("DEMEMBRANE_CACHE", str(tmp_path))
    dm.Material.from_expression("(I1 - 3)/2 + zeta*(I2 - 3)   ", zeta=0.01)
    (src,) = (tmp_path / "demembrane" / "materials").glob("material_*.py")
    code = src.read_text().split("import math", 1)[1]
    assert "zeta" not in code and "_p0" in code
