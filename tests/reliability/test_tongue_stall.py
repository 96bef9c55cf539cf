"""Issue 13, class 13 (the tongue boundary across a stall) and the stability-chart item of
class 11 (an order listed twice computes a tongue twice).

Where the boundary trace of a tongue stalls, the chart used to draw the stretch to where
it resumed as a straight chord.  Now the boundary is solved at fixed φac across the stall,
and whatever stays unresolved is flagged `uncertain` (dataset, JSON, figure).  A synthetic
tongue with a band where the test function fails or is ambiguous checks the mechanism
fast; the paper's case (a Krein collision of mode 1's pair with mode 4's multipliers on the
left boundary of the principal tongue) checks it against independent Floquet solves.
"""

import json

import matplotlib
import numpy as np
import pytest
from click.testing import CliRunner
from scipy.optimize import brentq

from demembrane.analyses.floquet import MathieuTest, MembraneFloquetTest
from demembrane.analyses.period_map import PeriodMap
from demembrane.analyses.response import dynamic_membrane
from demembrane.analyses.stability_chart import stability_chart, tongue_tips
from demembrane.analyses.tongue import Tongue, trace_tongue
from demembrane.cli import main
from demembrane.errors import InputError, NumericalError
from demembrane.solvers.tongue_stall import FILL_STEP

matplotlib.use("Agg")

# -- a synthetic tongue with a bad band ------------------------------------------------

TIP, W, LEAN, TOP = 2.0, 1.0, 1.0, 0.2


class BandedTongue:
    """g = (Ω − L)(Ω − R)/W² with L, R = TIP ∓ W·a − LEAN·a² (negative inside).  On the
    side `side` of the tongue (Ω beyond its middle) and for φac = a in `band`, g either
    fails ('fails': as where the harmonic orbit cannot be followed) or is offset by 0.3a²,
    which moves its root inward by 16% of the half-width, with `clear` False ('mixed': as
    where the pair of multipliers is ambiguous)."""

    def __init__(self, band, side, how):
        self.band, self.side, self.how = band, side, how
        self.evaluations, self.clear = 0, True

    @staticmethod
    def edges(a):
        return TIP - W * a - LEAN * a * a, TIP + W * a - LEAN * a * a

    def __call__(self, om, a):
        self.evaluations += 1
        lo, hi = self.edges(a)
        bad = self.band[0] < a < self.band[1] and self.side * (om - 0.5 * (lo + hi)) > 0
        self.clear = not (bad and self.how == "mixed")
        if bad and self.how == "fails":
            raise NumericalError("no orbit here")
        return (om - lo) * (om - hi) / W**2 + (0.3 * a * a if bad else 0.0)


def _edge(a, side):
    lo, hi = BandedTongue.edges(a)
    return lo if side < 0 else hi


BANDS = [(0.04, 0.07), (0.09, 0.12), (0.12, 0.16), (0.05, 0.15)]
CASES = [(b, s, h) for b in BANDS for s in (-1, 1) for h in ("fails", "mixed")]


@pytest.fixture(scope="module", params=CASES, ids=str)
def banded(request):
    band, side, how = request.param
    g = BandedTongue(band, side, how)
    return band, side, how, trace_tongue(g, TIP, 1.0, 3.0, TOP, k=1, min_width=0.0, width=0.3)


def test_unflagged_points_lie_on_the_boundary(banded):
    band, side, how, t = banded
    assert t.found and t.threshold == 0.0
    for (om, a), unsure in zip(t.boundary, t.uncertain):
        if unsure or a <= 0:
            continue
        err = min(abs(om - e) for e in BandedTongue.edges(a))
        # traced points: the corrector stops at 1e-7 scaled units (Ω scale ≈ 0.4 here);
        # solved points: Brent's method to 1e-9·tip
        assert err < 1e-6, (om, a)


@pytest.mark.parametrize("frac", [0.1, 0.3, 0.5, 0.7, 0.9])
def test_levels_are_resolved_outside_the_band_and_flagged_inside(banded, frac):
    band, side, how, t = banded
    a = frac * TOP
    cuts = t.cuts_at(a)
    assert len(cuts) == 2
    (left, u_left), (right, u_right) = cuts
    om, unsure = (left, u_left) if side < 0 else (right, u_right)
    other, other_unsure = (right, u_right) if side < 0 else (left, u_left)
    # the other side is traced throughout; a chord between traced points misses a
    # boundary of curvature 2·LEAN by at most LEAN·Δa²/4 with Δa ≤ 0.08·TOP (the
    # tracer's largest step): 6.4e-5
    assert not other_unsure
    assert abs(other - _edge(a, -side)) < 7e-5
    inside = band[0] < a < band[1]
    if inside:
        # no boundary can be computed there: whatever is reported must be flagged
        assert unsure
    elif not unsure:
        assert abs(om - _edge(a, side)) < 7e-5  # the same chord bound
    # flagged only near the band: solved levels every FILL_STEP·TOP past the stall, the
    # stretch next to the band bisected twice (a quarter step)
    if unsure:
        margin = FILL_STEP * TOP + 0.08 * TOP
        assert band[0] - margin < a < band[1] + margin


def test_the_bad_band_is_noted_and_flagged(banded):
    band, side, how, t = banded
    runs = t.uncertain_ranges()
    assert len(runs) == 1, (runs, t.notes)
    lo, hi = runs[0]
    assert lo <= band[0] + 0.25 * FILL_STEP * TOP and hi >= band[1]  # the band is covered
    assert any("not resolved" in n for n in t.notes)
    if how == "fails":
        assert any("stalled" in n and "solved at fixed" in n for n in t.notes), t.notes


A0 = 0.05  # the threshold of the damped synthetic tongue


class DampedBanded:
    """A damped tongue: g = (Ω − TIP)²/W² − (a² − A0²), negative inside, lifting off the
    axis at a = A0; the left trace goes round its bottom and up the right side.  A band
    on one side fails or is ambiguous as in `BandedTongue`."""

    def __init__(self, band, side, how):
        self.band, self.side, self.how = band, side, how
        self.evaluations, self.clear = 0, True

    @staticmethod
    def exact(om, a):
        return (om - TIP) ** 2 / W**2 - (a * a - A0 * A0)

    def __call__(self, om, a):
        self.evaluations += 1
        bad = self.band[0] < a < self.band[1] and self.side * (om - TIP) > 0
        self.clear = not (bad and self.how == "mixed")
        if bad and self.how == "fails":
            raise NumericalError("no orbit here")
        return self.exact(om, a) + (0.3 * (a * a - A0 * A0) if bad else 0.0)


@pytest.mark.parametrize(
    "band, side, how",
    [(b, s, h) for b in [(0.08, 0.11), (0.12, 0.15)] for s in (-1, 1) for h in ("fails", "mixed")],
)
def test_damped_tongue_past_a_stall_on_either_side(band, side, how):
    # on the right side the stall comes on the way up, after the bottom: the levels past
    # it are solved upwards and the trace goes on upwards
    g = DampedBanded(band, side, how)
    t = trace_tongue(g, TIP, 1.0, 3.0, TOP, k=1, min_width=0.0, width=0.3, damped=True)
    assert "left boundary: top" in t.notes  # one closed curve round the bottom
    # the threshold is the vertex of the parabola through the three lowest traced points,
    # here of a hyperbolic bottom (a = √(A0² + (Ω − TIP)²)) sampled at the trace's step:
    # 1% (0.4% seen), the tolerance of the verification test of the damped tongue
    assert abs(t.threshold - A0) < 1e-2 * A0
    for (om, a), unsure in zip(t.boundary, t.uncertain):
        if not unsure and a < TOP:  # (the top corners: where a step crosses φac_max)
            # on the boundary: the corrector's 1e-7 (scaled) and Brent's 1e-9·tip, as a
            # residual of g (|∇g| ≈ 2·0.2 here)
            assert abs(DampedBanded.exact(om, a)) < 1e-6, (om, a)
    runs = t.uncertain_ranges()
    assert len(runs) == 1
    lo, hi = runs[0]
    # the band is covered, and no more than a trace step and a fill step beyond it
    margin = 0.08 * TOP + FILL_STEP * TOP
    assert lo <= band[0] + 0.25 * FILL_STEP * TOP and hi >= band[1] - 0.25 * FILL_STEP * TOP
    assert band[0] - margin < lo and hi < band[1] + margin


@pytest.mark.parametrize("k, zeta", [(1, 0.0), (2, 0.0), (1, 0.01)])
def test_mathieu_tongues_have_nothing_uncertain(k, zeta):
    # no mixing, no stall: nothing may be flagged (a clean boundary stays clean)
    t = trace_tongue(MathieuTest(k, zeta=zeta), 2.0 / k, 0.3, 3.0, 0.2, k=k, min_width=0.0)
    assert t.found and not t.uncertain.any() and t.uncertain_ranges() == []


def test_tongue_flags_need_one_per_point():
    with pytest.raises(ValueError):
        Tongue(1, 1, 2.0, "period doubling", np.zeros((3, 2)), uncertain=[True])


# -- the paper's case: the Krein collision on the principal tongue of mode 1 ------------

P, DC = 0.1, 0.1


@pytest.fixture(scope="module")
def paper():
    """The principal tongue of mode 1 (λ0 = 3, P = 0.1, φ = 0.1), φac up to 0.05, as the
    stability-chart command computes it; and an independent test function."""
    m = dynamic_membrane(3.0)
    ch = stability_chart(m, P, DC, (4.0, 5.0), 0.05, modes=1, orders=(1,), workers=1)
    w1 = PeriodMap(m, P, DC).natural[0]
    g = MembraneFloquetTest(m, P, DC, mode=1, k=1, omega_min=0.8 * 2 * w1)
    return ch, ch.tongue(1, 1), g


def _independent_left_boundary(g, a):
    """brentq on the test function at fixed φac: from Ω = 4.475 (inside the tongue at
    these levels) outward in steps of 0.0025 until g > 0, then Brent on that step."""
    u = 4.475
    assert g(u, a) < 0
    while g(u - 0.0025, a) < 0:
        u -= 0.0025
    return brentq(lambda w: g(w, a), u - 0.0025, u, xtol=1e-10)


@pytest.mark.parametrize("a", [0.031, 0.033, 0.035, 0.036, 0.037, 0.039, 0.042])
@pytest.mark.slow
def test_paper_boundary_across_the_stall_is_the_floquet_boundary_or_flagged(paper, a):
    ch, t, g = paper
    (om, unsure), _ = t.cuts_at(a)
    if unsure:
        return
    # the requirement: the reported boundary within 1e-4 of Floquet's
    assert abs(om - _independent_left_boundary(g, a)) <= 1e-4


@pytest.mark.slow
def test_paper_stall_is_filled_not_flagged_wholesale(paper):
    ch, t, g = paper
    # the stall is there, and it is bridged by solved levels, not by a chord ...
    assert any("stalled" in n and "solved at fixed" in n for n in t.notes), t.notes
    # ... the level of the example (φac = 0.035, shares 0.9 vs 0.2 there) is
    # resolved, and only a short stretch where the pair is mixed stays uncertain
    (om, unsure), _ = t.cuts_at(0.035)
    assert not unsure
    runs = t.uncertain_ranges()
    assert runs and sum(hi - lo for lo, hi in runs) < 0.2 * ch.ac_max
    for lo, hi in runs:  # the crossing of the k = 3 tongue of mode 4, nowhere else
        assert 0.03 < lo < hi < 0.045


@pytest.mark.slow
def test_paper_unflagged_points_near_the_stall_bracket_the_floquet_boundary(paper):
    ch, t, g = paper
    left = [(p, u) for p, u in zip(t.boundary, t.uncertain) if p[0] < t.tip]
    near = [p for p, u in left if 0.028 < p[1] < 0.046 and not u]
    assert len(near) >= 4
    for om, a in near:
        # g changes sign across ±1e-4 in Ω: the boundary is within 1e-4 of the point
        assert g(om - 1e-4, a) > 0 > g(om + 1e-4, a), (om, a)


@pytest.mark.slow
def test_paper_outputs_carry_the_flags(paper, tmp_path):
    ch, t, g = paper
    d = json.loads(json.dumps(ch.to_dict()))
    td = d["tongues"][0]
    assert len(td["uncertain"]) == len(td["boundary"]) and any(td["uncertain"])
    assert td["uncertain_ac_ranges"] == [list(r) for r in t.uncertain_ranges()]
    assert any("not resolved" in n for n in td["notes"])
    assert d["stats"]["uncertain_points"] == int(t.uncertain.sum())
    ds = ch.to_xarray()
    assert ds["uncertain"].dtype == bool
    assert ds["uncertain"].values.tolist() == t.uncertain.tolist()
    assert "not resolved" in str(ds["tongue_notes"].values[0])
    path = tmp_path / "chart.nc"
    ds.to_netcdf(path, engine="h5netcdf")
    import xarray as xr

    with xr.open_dataset(path, engine="h5netcdf") as back:
        assert back["uncertain"].values.tolist() == t.uncertain.tolist()


@pytest.mark.slow
def test_paper_figure_draws_the_unresolved_stretch_dotted(paper, tmp_path):
    import matplotlib.pyplot as plt

    ch, t, g = paper
    ax = ch.plot()
    labels = ax.get_legend_handles_labels()[1]
    assert "boundary not resolved (uncertain)" in labels
    dotted = [ln for ln in ax.get_lines() if ln.get_linestyle() == ":" and len(ln.get_xdata())]
    flagged = t.boundary[t.uncertain]
    xs = np.concatenate([ln.get_xdata() for ln in dotted])
    assert all(np.isclose(xs, x).any() for x in flagged[:, 0])
    ax.figure.savefig(tmp_path / "chart.png", dpi=60)
    plt.close(ax.figure)
    assert (tmp_path / "chart.png").stat().st_size > 0


# -- class 11: an order listed twice is one tongue ------------------------------------


@pytest.mark.parametrize(
    "orders, want", [((1, 1), [1]), ((1, 1, 3), [1, 3]), ((3, 1, 3, 1), [1, 3]), ((3, 3), [3])]
)
def test_tongue_tips_once_per_mode_and_order(orders, want):
    natural = np.array([2.3, 3.65, 5.25, 6.7])
    tips = tongue_tips(natural, 0.1, 0.5, 12.0, 4, orders)
    assert len(tips) == len(set((n, k) for n, k, _ in tips))
    assert sorted({k for _, k, _ in tips}) == want


class _Counted:
    """A stand-in for `map_points` that counts the tongues asked for and traces none."""

    def __init__(self):
        self.jobs = []

    def __call__(self, fn, jobs, **kw):
        self.jobs += list(jobs)
        return [
            Tongue(j.mode, j.k, j.tip, "period doubling", np.zeros((0, 2)), notes=["stub"])
            for j in jobs
        ]


@pytest.mark.parametrize("orders", [(1, 1), (1, 1, 1), (1, 3, 1, 3)])
def test_chart_computes_each_tongue_once(monkeypatch, orders):
    import demembrane.parallel as parallel

    counted = _Counted()
    monkeypatch.setattr(parallel, "map_points", counted)
    m = dynamic_membrane(3.0, elements=3, order=4)
    ch = stability_chart(m, P, DC, (4.0, 5.0), 0.05, modes=4, orders=orders)
    keys = [(j.mode, j.k) for j in counted.jobs]
    assert len(keys) == len(set(keys)) == len(ch.tongues) == len(set(orders))
    assert {k for _, k in keys} <= set(orders)


@pytest.mark.parametrize("orders", ["1,1", "1,1,1", "3,1,3"])
def test_cli_orders_listed_twice_make_one_tongue_each(monkeypatch, orders):
    import demembrane.parallel as parallel

    counted = _Counted()
    monkeypatch.setattr(parallel, "map_points", counted)
    args = ["stability-chart", "--omega", "4:5", "--modes", "4", "--orders", orders]
    args += ["--pressure", "0.1", "--voltage", "0.1", "--elements", "3", "--order", "4"]
    r = CliRunner().invoke(main, args + ["--json"])
    assert r.exit_code == 0, r.output
    d = json.loads(r.stdout)
    keys = list(zip(d["tongue_tips"]["mode"], d["tongue_tips"]["order"]))
    # tips in 4…5 on this mesh: 2ω1 = 4.79 (k = 1) and 2ω4/3 = 4.68 (k = 3)
    assert len(keys) == len(set(keys)) == len(counted.jobs) == len(set(orders.split(",")))


@pytest.mark.parametrize(
    "args, needle",
    [
        (["--modes", "1,1"], "--modes"),
        (["--modes", "0"], "--modes"),
        (["--orders", "2"], "--orders"),
        (["--orders", "1,-1"], "--orders"),
        (["--orders", "1,,3"], "--orders"),
        (["--omega", "5:4"], "--omega"),
        (["--omega", "nan:5"], "--omega"),
        (["--omega", "4:1e400"], "--omega"),
        (["--ac", "0:-1"], "--ac"),
        (["--ac", "0:nan"], "--ac"),
        (["--case", "vhb4905", "--frequency", "80:20"], "--frequency"),
    ],
)
def test_cli_refuses_bad_modes_and_orders_in_one_line(args, needle):
    r = CliRunner().invoke(main, ["stability-chart", *args])
    assert r.exit_code == 2, r.output
    assert len(r.stderr.strip().splitlines()) == 1 and needle in r.stderr, r.stderr


@pytest.mark.parametrize(
    "kw, name",
    [
        ({"orders": ()}, "orders"),
        ({"orders": (2,)}, "orders"),
        ({"orders": (1.5,)}, "orders"),
        ({"orders": "13"}, "orders"),
        ({"orders": (True,)}, "orders"),
        ({"modes": 0}, "modes"),
        ({"modes": True}, "modes"),
        ({"modes": 2.5}, "modes"),
        ({"omega_range": (np.nan, 5.0)}, "omega_range start"),
        ({"omega_range": (4.0,)}, "omega_range"),
        ({"omega_range": (5.0, 4.0)}, "omega_range"),
        ({"ac_max": 0.0}, "ac_max"),
        ({"ac_max": np.inf}, "ac_max"),
    ],
)
def test_library_refuses_bad_modes_and_orders(kw, name):
    m = dynamic_membrane(3.0, elements=3, order=4)
    args = {"omega_range": (4.0, 5.0), "ac_max": 0.05, **kw}
    with pytest.raises(InputError, match=name):
        stability_chart(m, P, DC, **args)


class _Flagged(_Counted):
    """As `_Counted`, but each tongue has a boundary with one uncertain stretch."""

    def __call__(self, fn, jobs, **kw):
        self.jobs += list(jobs)
        out = []
        for j in jobs:
            tip, top = j.tip, j.ac_max
            b = np.array([[tip, 0.0], [0.9 * tip, top], [1.1 * tip, top], [1.05 * tip, 0.5 * top]])
            out.append(
                Tongue(
                    j.mode, j.k, tip, "period doubling", b, 0.0, ["stub"], uncertain=[0, 0, 0, 1]
                )
            )
        return out


@pytest.mark.parametrize("case", [False, True])
def test_cli_reports_the_uncertain_stretch_in_text_and_json(monkeypatch, case):
    import demembrane.parallel as parallel

    monkeypatch.setattr(parallel, "map_points", _Flagged())
    args = ["stability-chart", "--modes", "1", "--orders", "1", "--elements", "3", "--order", "4"]
    args += (
        ["--case", "vhb4905", "--frequency", "40:80", "--ac", "0:1kV"]
        if case
        else ["--omega", "3:6", "--pressure", "0.1", "--voltage", "0.1"]
    )
    r = CliRunner().invoke(main, args)
    assert r.exit_code == 0, r.output
    assert "boundary not resolved (uncertain) at φac" in r.stdout
    r = CliRunner().invoke(main, args + ["--json"])
    d = json.loads(r.stdout)
    t = d["tongues"]
    assert t["uncertain"] == [False, False, False, True] and set(t["mode"]) == {1}
    # the segments next to the flagged point span φac from half the top to the top and
    # back down to the tip
    ranges = d["uncertain_ranges"]
    assert len(ranges["voltage_ac_low"]) == 1 and ranges["mode"] == [1]
    lo, hi = ranges["voltage_ac_low"][0], ranges["voltage_ac_high"][0]
    top = d["voltage_ac_max"]
    assert lo == 0.0 and hi == pytest.approx(top)
    if case:
        # in SI (V): the range converted from the normalised one ends at --ac's 1 kV
        assert d["units"]["voltage_ac_high"] == "V" and hi == pytest.approx(1000.0)
