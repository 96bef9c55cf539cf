"""Spreads in case files (issue 18, item 2): bad spreads give one line naming the key and
exit status 2; a case without spreads loads exactly as before; bad options of
`uncertainty` are refused before any solve."""

from __future__ import annotations

import numpy as np
import pytest

from demembrane.cases import load_case
from demembrane.errors import InputError

from ._cli import one_line_error, run

BASE = """
[material]
relative_permittivity = 4.55
shear_modulus = "{mu}"

[membrane]
prestretch = 3
undeformed_radius = "14.8 mm"
thickness = "0.5 mm"
electrode_mass_ratio = 4
density = "960 kg/m^3"

[loads]
pressure = "80 Pa"
"""


def case_file(tmp_path, mu="25.1 kPa", extra=""):
    path = tmp_path / "c.toml"
    path.write_text(BASE.format(mu=mu) + extra)
    return str(path)


BAD = [
    # (shear_modulus, extra text, words the one line must hold)
    (
        "25.1 kPa",
        '[uncertainty.shear_modulus]\nspread = "4%"\n',
        ("uncertainty.shear_modulus", "distribution"),
    ),
    ("25.1 kPa ± -4%", "", ("material.shear_modulus", "> 0")),
    (
        "25.1 kPa",
        '[uncertainty.shear_modulus]\ndistribution = "normal"\nspread = "-1 kPa"\n',
        ("uncertainty.shear_modulus.spread", "> 0"),
    ),
    (
        "25.1 kPa",
        '[uncertainty.shear_modulus]\ndistribution = "gaussian"\nspread = "4%"\n',
        ("uncertainty.shear_modulus.distribution", "normal, uniform, lognormal"),
    ),
    (
        "25.1 kPa",
        '[uncertainty.relative_permittivity]\ndistribution = "uniform"\nlow = 5\nhigh = 4\n',
        ("uncertainty.relative_permittivity", "high must exceed low"),
    ),
    ("25.1 kPa ±", "", ("material.shear_modulus", "spread after ± is missing")),
    ("25.1 kPa ± 4 m", "", ("material.shear_modulus", "wrong dimension")),
    (
        "25.1 kPa",
        '[operation]\nband_low = "20 Hz ± 1 Hz"\nband_high = "200 Hz"\n',
        ("operation.band_low", "cannot carry a spread"),
    ),
    (
        "25.1 kPa",
        '[uncertainty.frequency]\ndistribution = "normal"\nspread = "1%"\n',
        ("loads.frequency", "cannot carry a spread"),
    ),
    (
        "25.1 kPa",
        '[uncertainty.modulus]\ndistribution = "normal"\nspread = "1%"\n',
        ("uncertainty.modulus", "unknown key", "shear_modulus"),
    ),
    (
        "25.1 kPa",
        '[uncertainty.shear_modulus]\ndistribution = "normal"\nsigma = "1%"\n',
        ("uncertainty.shear_modulus.sigma", "not a field"),
    ),
    (
        "25.1 kPa ± 1%",
        '[uncertainty.shear_modulus]\ndistribution = "normal"\nspread = "1%"\n',
        ("material.shear_modulus", "twice"),
    ),
    (
        "25.1 kPa",
        '[uncertainty.shear_modulus]\ndistribution = "normal"\nlow = "1 kPa"\n',
        ("uncertainty.shear_modulus.low", "uniform"),
    ),
    (
        "25.1 kPa",
        '[uncertainty.shear_modulus]\ndistribution = "normal"\nspread = "1 + 1"\n',
        ("uncertainty.shear_modulus.spread",),
    ),
]


@pytest.mark.parametrize("mu, extra, words", BAD)
def test_bad_spread_is_one_line_naming_the_key(tmp_path, mu, extra, words):
    path = case_file(tmp_path, mu, extra)
    with pytest.raises(InputError) as err:
        load_case(path)
    for w in words:
        assert w in str(err.value), (w, str(err.value))
    # the command line: one line on stderr, exit 2, before any solve
    rc, _, stderr = run("uncertainty", path, "--samples", "32")
    one_line_error(rc, stderr, 2, words[0])


def test_case_without_spreads_loads_as_before(tmp_path):
    plain = load_case(case_file(tmp_path))
    assert plain.uncertainty == ()
    assert plain.shear_modulus == 25.1e3 and plain.source["material"]["shear_modulus"] == "25.1 kPa"
    rc, _, stderr = run("uncertainty", case_file(tmp_path), "--samples", "32")
    one_line_error(rc, stderr, 2, "carries no spreads")


def test_spread_leaves_the_nominal_case_unchanged(tmp_path):
    """The nominal values of a case with spreads are those of the case without them."""
    plain = load_case(case_file(tmp_path))
    spread = load_case(case_file(tmp_path, "25.1 kPa ± 4%"))
    assert spread == plain  # Case equality leaves `uncertainty` out
    assert spread.to_setup() == plain.to_setup()
    (s,) = spread.uncertainty
    assert (s.key, s.distribution, s.nominal) == ("material.shear_modulus", "normal", 25.1e3)
    assert s.scale == pytest.approx(0.04 * 25.1e3, rel=1e-15)  # 4% of the value: σ


def test_spread_forms(tmp_path):
    """±, +/-, an absolute spread, the table's three distributions and low/high."""
    extra = (
        '[uncertainty.density]\ndistribution = "uniform"\nlow = "900 kg/m^3"\n'
        'high = "1000 kg/m^3"\n'
        '[uncertainty."membrane.thickness"]\ndistribution = "lognormal"\nspread = "2%"\n'
        '[uncertainty.relative_permittivity]\ndistribution = "uniform"\nsd = 0.1\n'
    )
    c = load_case(case_file(tmp_path, "25.1 kPa +/- 1 kPa", extra))
    by = {s.key: s for s in c.uncertainty}
    assert by["material.shear_modulus"].scale == 1000.0
    assert (by["membrane.density"].low, by["membrane.density"].high) == (900.0, 1000.0)
    assert by["membrane.thickness"].scale == pytest.approx(0.02, rel=1e-12)  # σ_ln = s/x0
    assert (
        by["material.relative_permittivity"].low,
        by["material.relative_permittivity"].high,
    ) == pytest.approx((4.45, 4.65))
    # --set carries a spread as a file does
    c = load_case("vhb4910", ["shear_modulus=26 kPa ± 2%"])
    assert c.uncertainty[0].scale == pytest.approx(520.0)


def test_preset_spreads_are_documented():
    c = load_case("vhb4905")
    by = {s.key: s for s in c.uncertainty}
    assert set(by) == {"material.shear_modulus", "membrane.density"}
    assert by["material.shear_modulus"].sd == pytest.approx(0.04 * 25.1e3)
    assert (by["membrane.density"].low, by["membrane.density"].high) == pytest.approx((912, 1008))


@pytest.mark.parametrize(
    "args, word",
    [
        (["--samples", "10"], "--samples"),  # fewer than 8(d + 2) = 32
        (["--samples", "99999999"], "--samples"),
        (["--seed", "-1"], "--seed"),
        (["--modes", "0"], "--modes"),
        (["--frequency-limit", "-5 Hz"], "--frequency-limit"),
        (["--frequency-limit", "5 m"], "--frequency-limit"),
        (["--out", "/tmp/x.txt"], "--out"),
    ],
)
def test_bad_options_are_one_line(args, word):
    rc, _, stderr = run("uncertainty", "vhb4905", *args)
    one_line_error(rc, stderr, 2, word)


def test_failed_samples_are_counted_not_dropped():
    """A pressure spread across the critical pressure (564.6 Pa at these values): the
    samples beyond it fail with their reason and are counted; they keep their critical
    pressure and negative margin (in every statistic: the probability of exceeding is the
    share of them), and only f1, which does not exist there, is NaN."""
    from demembrane import uncertainty

    case = load_case("vhb4905", ["pressure=540 Pa ± 5%"])  # with the preset's μ and ρ
    res = uncertainty(case, 60, modes=1, progress=False, workers=1, linearised=False)
    ok = res.status == "ok"
    assert res.failed == (~ok).sum() > 0 and ok.sum() > 0
    assert res.failed + ok.sum() == res.stats["solves"] == 60  # 12 rows × (d + 2), d = 3
    assert set(res.failures) == {"beyond a critical load"}
    assert all("critical" in e and " Pa" in e for e in res.failure_examples)
    q = list(res.quantities)
    f1, pc, margin = (
        res.values[..., q.index(k)] for k in ("f1", "critical_pressure", "pressure_margin")
    )
    assert np.isnan(f1[~ok]).all() and np.isfinite(f1[ok]).all()
    assert np.isfinite(pc).all() and np.isfinite(margin).all()
    # each point's critical pressure is p_c ∝ μH/A (φ = 0, the same normalised problem:
    # equal to rounding, 1e-9), and it is beyond it exactly where its margin is < 0
    crit = res.nominal["critical_pressure"]
    p = res.inputs[..., list(res.parameters).index("loads.pressure")]
    mu = res.inputs[..., list(res.parameters).index("material.shear_modulus")] / 25.1e3
    np.testing.assert_allclose(pc, crit * mu, rtol=1e-9)
    np.testing.assert_allclose(margin, crit * mu - p, rtol=1e-9, atol=1e-9 * crit)
    assert ((margin < 0) == ~ok).all()
    assert res.statistics("f1")["n"] == ok[:2].sum()
    st = res.statistics("pressure_margin")
    share = (~ok[:2]).mean()
    assert st["n"] == ok[:2].size and st["p_exceed"] == pytest.approx(share, abs=1e-12)
    assert st["p_exceed_se"] == pytest.approx(np.sqrt(share * (1 - share) / st["n"]))
    assert st["q05"] < 0  # P(margin < 0) > 5%: its 5% quantile is negative
    rc, out, _ = run(
        "uncertainty",
        "vhb4905",
        "--set",
        "pressure=540 Pa ± 5%",
        "--samples",
        "60",
        "--modes",
        "1",
        "--quiet",
        "--workers",
        "1",
    )
    assert rc == 0 and f"P(beyond the critical pressure) = {100 * share:.3g}%" in out


OUT_OF_RANGE = [
    # (--set items, words the one line must hold): a spread whose support leaves the
    # key's accepted range is refused at load time, not turned into failed samples
    (
        [],
        '[uncertainty.pressure]\ndistribution = "uniform"\nlow = "-50 Pa"\nhigh = "100 Pa"\n',
        ("uncertainty.pressure", "loads.pressure must be ≥ 0"),
    ),
    (
        [],
        '[uncertainty.prestretch]\ndistribution = "uniform"\nspread = 2.5\n',
        ("uncertainty.prestretch", "membrane.prestretch must be ≥ 1"),
    ),
    (
        [],
        '[uncertainty.voltage]\ndistribution = "normal"\nspread = "100 V"\n',
        ("uncertainty.voltage", "loads.voltage must be ≥ 0", "lognormal"),
    ),
    (["material.shear_modulus=25.1 kPa ± 400%"], "", ("material.shear_modulus", "> 0")),
    (
        [],
        '[uncertainty.alpha]\ndistribution = "uniform"\nspread = 0.5\n',
        ("uncertainty.alpha", "in [0, 1)"),
    ),
]


@pytest.mark.parametrize("sets, extra, words", OUT_OF_RANGE)
def test_spread_outside_the_accepted_range_is_refused(tmp_path, sets, extra, words):
    text = BASE.format(mu="25.1 kPa") + 'voltage = "0 V"\n'
    if "alpha" in extra:
        text = text.replace("[material]", '[material]\nmodel = "mooney-rivlin"\nalpha = 0.2')
    path = tmp_path / "c.toml"
    path.write_text(text + extra)
    with pytest.raises(InputError) as err:
        load_case(str(path), sets)
    for w in words:
        assert w in str(err.value), (w, str(err.value))
    args = [a for s in sets for a in ("--set", s)]
    rc, _, stderr = run("uncertainty", str(path), *args, "--samples", "40")
    one_line_error(rc, stderr, 2, words[0])


def test_spread_inside_the_range_loads():
    """The limits are those of the key: a normal spread with < 1e-3 outside (σ = 10% of
    a modulus: 1e-23 below 0) and a uniform pressure down to 0 are kept."""
    case = load_case("vhb4905", ["material.shear_modulus=25.1 kPa ± 10%"])
    assert case.uncertainty[0].scale == pytest.approx(2510.0)
    case = load_case("vhb4905", ["loads.pressure=50 Pa ± 15 Pa"])  # 4e-4 below 0: kept
    assert [s for s in case.uncertainty if s.name == "pressure"][0].outside(
        0.0, np.inf
    ) == pytest.approx(4.29e-4, rel=1e-2)


def test_failure_reasons_give_si():
    """A failed sample's reason gives its loads in SI through the case's scales, as
    `critical` does, never the normalised numbers of the solver's message."""
    from demembrane.analyses.uncertainty_forward import _line

    s = load_case("vhb4905").scales
    msg = ValueError("bifurcation near voltage=0.298538; try a finer mesh\nmore")
    v = f"{float(s.from_voltage(0.298538)):.6g} V"
    assert _line(msg, s) == f"bifurcation near voltage {v}; try a finer mesh"
    msg = ValueError(
        "no stable equilibrium at pressure=0.799911, voltage=0 for prestretch=3: the critical "
        "pressure at voltage=0 is 0.666592; past it"
    )
    p1, p2 = (f"{float(s.from_pressure(x)):.6g} Pa" for x in (0.799911, 0.666592))
    assert _line(msg, s) == (
        f"no stable equilibrium at pressure {p1}, voltage 0 V for prestretch=3: the critical "
        f"pressure at voltage 0 V is {p2}; past it"
    )


def test_few_rows_or_indices_outside_the_unit_interval_are_warned():
    """At the fewest rows (8) the indices are rough: a `warning:` line on stderr and the
    same sentence in the notes of every output; an index outside [−0.1, 1.1] is warned of
    too; none at 64 rows with the indices in range, whatever their intervals (a bootstrap
    interval about an index of 1 reaches past 1 at any sample size)."""
    import json

    from demembrane.analyses.uncertainty import _sobol_warnings
    from demembrane.solvers.sobol import SobolIndices

    rc, out, err = run("uncertainty", "vhb4905", "--samples", "32", "--quiet", "--json")
    assert rc == 0
    warned = [line for line in err.splitlines() if line.startswith("warning:")]
    assert any("8 rows" in w for w in warned)
    notes = json.loads(out)["notes"]
    for w in warned:
        assert w.removeprefix("warning: ") in notes
    ok = SobolIndices(
        np.array([0.3]), np.array([0.4]), np.array([[0.0, 0.6]]), np.array([[0.2, 1.05]]), 1.0, 64
    )
    assert _sobol_warnings({"f1": ok}, 64) == []
    wide = SobolIndices(ok.first, ok.total, ok.first_ci, np.array([[0.2, 1.9]]), 1.0, 64)
    assert _sobol_warnings({"f1": wide}, 64) == []
    bad = SobolIndices(ok.first, np.array([1.25]), ok.first_ci, ok.total_ci, 1.0, 64)
    (warning,) = _sobol_warnings({"f1": bad}, 64)
    assert "f1" in warning and "[-0.1, 1.1]" in warning
