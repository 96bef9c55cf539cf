"""The physics-free tongue tracer (solvers.tongue, tongue_stall, polygon) on analytic
regions, and the stability chart's calling convention (issue 14)."""

import ast
import pickle
from pathlib import Path

import numpy as np
import pytest

from demembrane.errors import InputError, NumericalError
from demembrane.solvers import polygon
from demembrane.solvers.tongue import Wording, trace_tongue_boundary

TIP, W, LEAN, TOP = 2.0, 1.0, 1.0, 0.2


class Wedge:
    """g = (u − L)(u − R) with L, R = TIP ∓ W·v − LEAN·v² (negative inside); with `band`,
    g is ambiguous (clear False, root moved inward) on the right for v in the band."""

    def __init__(self, band=None):
        self.band, self.evaluations, self.clear = band, 0, True

    @staticmethod
    def edges(v):
        return TIP - W * v - LEAN * v * v, TIP + W * v - LEAN * v * v

    def __call__(self, u, v):
        self.evaluations += 1
        lo, hi = self.edges(v)
        bad = self.band is not None and self.band[0] < v < self.band[1] and u > 0.5 * (lo + hi)
        self.clear = not bad
        return (u - lo) * (u - hi) + (0.3 * v * v if bad else 0.0)


def test_a_clean_tongue_is_traced_to_its_tip_in_generic_words():
    g = Wedge()
    t = trace_tongue_boundary(g, TIP, 1.0, 3.0, TOP, width=0.3, min_width=0.0)
    assert t.threshold == 0.0 and not t.uncertain.any() and t.evaluations == g.evaluations
    assert t.notes == ["left boundary: tip", "right boundary: tip"]
    for u, v in t.boundary:
        # the corrector stops at 1e-7 scaled units, Brent's method at 1e-10·tip: 1e-6 in u
        assert min(abs(u - e) for e in Wedge.edges(v)) < 1e-6
    # cut at mid height, the polygon's width is the analytic one to the chord error of a
    # boundary of curvature 2·LEAN traced in steps ≤ 0.08·TOP: LEAN·(0.08·TOP)²/4 = 6.4e-5
    cuts = [u for u, _ in polygon.cuts_at(t.boundary, t.uncertain, 0.1)]
    assert len(cuts) == 2 and abs((cuts[1] - cuts[0]) - 2 * W * 0.1) < 1.3e-4


def test_past_a_stall_the_levels_are_solved_and_noted_in_the_callers_words():
    from demembrane.solvers.tongue import _Tracer
    from demembrane.solvers.tongue_stall import FILL_STEP, bridge

    # the right boundary traced down to v = 0.15 stalls there; below, g is ambiguous
    # (clear False) down to v = 0.1: those levels are solved but flagged, the first clear
    # one below resumes the trace
    g = Wedge((0.1 - 1e-9, 0.15))
    words = Wording(level="a", ambiguous="the test is mixed")
    tr = _Tracer(g, TIP, 1.0, 3.0, (1.4, 2.6), 40, words, top=TOP, floor=1e-3 * TOP)
    tr.scale = (0.4, TOP)
    vs = np.array([0.19, 0.17, 0.15])
    pts = np.column_stack([Wedge.edges(vs)[1], vs])
    points, flags, resume = bridge(tr, pts, [False] * 3, +1, -1)
    assert resume is not None and resume[1] < 0.1
    assert abs(resume[0] - Wedge.edges(resume[1])[1]) < 1e-8  # Brent to 1e-9·tip
    levels = points[:, 1]
    assert np.all(np.diff(levels) < 0)  # in the order of the trace (down)
    band = levels > 0.1 - 1e-6
    assert np.array_equal(flags, band)  # the band's levels, and only they
    assert np.allclose(np.diff(levels[band]), -FILL_STEP * TOP)  # every fill step
    (note,) = tr.notes
    assert note.startswith("right boundary stalled at a = 0.15; solved at fixed a = ")
    assert note.endswith(
        f"the test is mixed at a = 0.1, 0.11, 0.12, 0.13, 0.14; traced on from a = {resume[1]:.4g}"
    )


def test_a_lifted_region_has_its_threshold():
    a0 = 0.05

    def g(u, v):  # a hyperbolic bottom at v = a0
        return (u - TIP) ** 2 - (v * v - a0 * a0)

    t = trace_tongue_boundary(g, TIP, 1.0, 3.0, TOP, width=0.3, min_width=0.0, lifted=True)
    assert "left boundary: top" in t.notes  # round the bottom: one closed curve
    # the vertex of the parabola through the three lowest points of a bottom sampled at
    # the trace's step: 1% (as in tests/reliability/test_tongue_stall.py)
    assert abs(t.threshold - a0) < 1e-2 * a0


def test_a_narrow_tongue_is_drawn_as_a_wedge_and_says_so():
    def g(u, v):  # width 2e-4·v at the tip 2: narrower than 2e-3·tip at the top
        return (u - TIP) ** 2 - (1e-4 * v) ** 2

    t = trace_tongue_boundary(g, TIP, 1.0, 3.0, TOP, width_exponent=3)
    assert t.boundary.shape == (42, 2) and t.threshold == 0.0
    assert "width ∝ v^3 and lean ∝ v²" in t.notes[-1] and "not traced" in t.notes[-1]
    half = 0.5 * (t.boundary[21, 0] - t.boundary[20, 0])  # the top points
    # each top root to Brent's xtol, 1e-10·tip = 2e-10: 1e-5 of the half-width
    assert half == pytest.approx(1e-4 * TOP, rel=2e-5)
    lifted = trace_tongue_boundary(g, TIP, 1.0, 3.0, TOP, lifted=True)
    assert lifted.threshold is None and lifted.boundary[:, 1].min() == pytest.approx(0.9 * TOP)


def test_no_region_and_a_failing_test_function_are_noted():
    t = trace_tongue_boundary(lambda u, v: 1.0 + u * u, TIP, 1.0, 3.0, TOP)
    assert t.boundary.shape == (0, 2) and t.threshold is None
    assert t.notes == [f"no instability up to v = {TOP:g} within ±10% of the tip"]

    def fails(u, v):
        raise NumericalError("nothing here")

    t = trace_tongue_boundary(fails, TIP, 1.0, 3.0, TOP, wording=Wording(failed="no orbit"))
    assert len(t.notes) == 4 and t.notes[0] == f"no orbit at v = {TOP:g}: nothing here"
    # nothing is known at any level: not "no instability" but a band not resolved
    assert t.unresolved == (0.0, TOP) and t.notes[-1].startswith("not traced from v = 0 up")

    def fails_at_the_top(u, v):  # g cannot be followed above 0.8·TOP, and is stable below
        if v > 0.8 * TOP:
            raise NumericalError("nothing here")
        return 1.0 + u * u

    t = trace_tongue_boundary(fails_at_the_top, TIP, 1.0, 3.0, TOP)
    assert t.boundary.shape == (0, 2) and t.unresolved == pytest.approx((0.7 * TOP, TOP))


def test_a_wedge_from_unclear_top_points_is_uncertain():
    class Narrow:  # the narrow tongue above, with g not clear (another orbit) at the top
        clear = True

        def __call__(self, u, v):
            self.clear = v < 0.9 * TOP
            return (u - TIP) ** 2 - (1e-4 * v) ** 2

    t = trace_tongue_boundary(Narrow(), TIP, 1.0, 3.0, TOP, width_exponent=3)
    assert "not traced" in t.notes[-1] and t.uncertain.all()


def test_a_wedge_drawn_from_below_the_top_is_flagged_with_its_band():
    def g(u, v):  # the narrow tongue above, g failing above 0.8·TOP
        if v > 0.8 * TOP:
            raise NumericalError("no orbit")
        return (u - TIP) ** 2 - (1e-4 * v) ** 2

    t = trace_tongue_boundary(g, TIP, 1.0, 3.0, TOP, width_exponent=3)
    assert t.uncertain.all() and t.unresolved == pytest.approx((0.7 * TOP, TOP))
    assert any(n.startswith("not traced from v = 0.14 up to 0.2") for n in t.notes)


def test_a_top_level_where_g_jumps_across_zero_is_noted_and_the_rest_flagged():
    # the wedge of the first test, whose right boundary at v > 0.8·TOP is a jump of g
    # across zero (two coexisting orbits): Brent's method cannot converge on it there
    def g(u, v):
        lo, hi = Wedge.edges(v)
        if v > 0.8 * TOP and u > TIP:
            return -1.0 if u < hi else 1.0
        return (u - lo) * (u - hi)

    t = trace_tongue_boundary(g, TIP, 1.0, 3.0, TOP, width=0.3, min_width=0.0)
    assert t.notes[0].startswith(f"the boundary at v = {TOP:g} is not resolved: no root")
    top = t.boundary[:, 1].max()
    assert top == pytest.approx(0.7 * TOP)  # traced from the next level down
    # the region above the level it was traced from is not resolved: its corners say so
    assert np.array_equal(t.uncertain, t.boundary[:, 1] >= top) and t.uncertain.sum() == 2
    assert t.unresolved == pytest.approx((0.7 * TOP, TOP))
    # and so does the tongue: a level in that band has no width to trust
    from demembrane.analyses.tongue import trace_tongue

    tongue = trace_tongue(g, TIP, 1.0, 3.0, TOP, width=0.3, min_width=0.0)
    assert not tongue.resolved_at(0.9 * TOP) and tongue.resolved_at(0.5 * TOP)
    assert tongue.width_at(0.9 * TOP) is None
    assert tongue.uncertain_ranges()[-1] == pytest.approx((0.7 * TOP, TOP))
    assert tongue.to_dict()["unresolved_ac"] == pytest.approx([0.7 * TOP, TOP])
    # the chart's dataset, its query and its figure carry the band too
    import matplotlib

    matplotlib.use("Agg")
    from demembrane.analyses.stability_chart import StabilityChart

    ch = StabilityChart([tongue], (1.0, 3.0), TOP, np.array([1.0]))
    ds = ch.to_xarray()
    assert float(ds["tongue_unresolved_low"][0]) == pytest.approx(0.7 * TOP)
    assert float(ds["tongue_unresolved_high"][0]) == pytest.approx(TOP)
    assert ch.unresolved_at(0.9 * TOP) == [(0, 1)] and ch.unresolved_at(0.5 * TOP) == []
    ax = ch.plot()
    assert any(c.get_hatch() == "//" for c in ax.collections)


def test_polygon_geometry():
    square = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    flags = np.array([False, False, True, False])
    assert polygon.segments(4) == [(0, 1), (1, 2), (2, 3), (3, 0)]
    assert polygon.segments(2) == [(0, 1)]
    assert polygon.cuts_at(square, flags, 0.5) == [(0.0, False), (1.0, True)]
    assert polygon.uncertain_ranges(square, flags) == [(0.0, 1.0)]
    # a run through the closing segment joins the first one
    assert polygon.uncertain_ranges(square, np.array([True, False, False, False])) == [(0.0, 1.0)]
    tall = np.array([[0.0, 0.0], [1.0, 2.0], [2.0, 0.0]])
    clipped, f = polygon.clip_top(tall, np.array([False, True, False]), 1.0)
    assert clipped.tolist() == [[0.0, 0.0], [0.5, 1.0], [1.5, 1.0], [2.0, 0.0]]
    assert f.tolist() == [False, True, True, False]
    bowl = np.array([[-1.0, 2.0], [0.0, 1.0], [1.0, 2.0]])
    # the vertex of v = 1 + u², to the rounding of a least-squares fit
    assert polygon.lowest_level(bowl, 0.5) == pytest.approx(1.0, abs=1e-14)
    assert polygon.lowest_level(bowl, 1.0) == 0.0  # it reaches the floor


def test_the_solvers_know_no_physics():
    src = Path(__file__).resolve().parents[2] / "src" / "demembrane" / "solvers"
    for name in ("tongue.py", "tongue_stall.py", "polygon.py"):
        tree = ast.parse((src / name).read_text())
        mods = {n.module or "" for n in ast.walk(tree) if isinstance(n, ast.ImportFrom)}
        mods |= {a.name for n in ast.walk(tree) if isinstance(n, ast.Import) for a in n.names}
        assert not {
            m for m in mods if m.lstrip(".").split(".")[0] in ("membrane", "materials", "analyses")
        }, (name, mods)


# -- the chart's calling convention ----------------------------------------------------


@pytest.fixture(scope="module")
def spec():
    from demembrane.membrane import MembraneSpec

    return MembraneSpec(3.0, mesh="dynamics")


def test_chart_takes_a_spec_and_sends_it_to_the_workers(monkeypatch, spec):
    import demembrane.parallel as parallel
    from demembrane.analyses.stability_chart import stability_chart
    from demembrane.analyses.tongue import Tongue

    jobs = []

    def stub(fn, items, **kw):
        jobs.extend(items)
        return [Tongue(j.mode, j.k, j.tip, "period doubling", np.zeros((0, 2))) for j in items]

    monkeypatch.setattr(parallel, "map_points", stub)
    ch = stability_chart(spec, 0.1, 0.01, (4.0, 5.0), 0.02, modes=1, orders=(1,))
    assert len(jobs) == 1 and jobs[0].membrane == spec and jobs[0].voltage == 0.01
    assert pickle.loads(pickle.dumps(jobs[0])) == jobs[0]  # what a worker receives
    assert ch.voltage == 0.01 and ch.to_dict()["dc"] == 0.01  # the JSON key is unchanged


@pytest.mark.slow
def test_chart_of_a_spec_is_the_chart_of_its_membrane(spec):
    from demembrane.analyses.stability_chart import stability_chart

    args = (0.1, 0.01, (4.0, 5.0), 0.01)
    a = stability_chart(spec, *args, modes=1, orders=(1,), workers=1)
    b = stability_chart(spec.build(), *args, modes=1, orders=(1,), workers=1)
    assert len(a.tongues) == len(b.tongues) == 1 and a.tongues[0].found
    # the same membrane, the same arithmetic: bitwise
    assert np.array_equal(a.tongues[0].boundary, b.tongues[0].boundary)


@pytest.mark.parametrize(
    "kw, parameter",
    [
        ({"omega_range": (5.0, 4.0)}, "omega_range"),
        ({"ac_max": -1.0}, "ac_max"),
        ({"modes": 0}, "modes"),
        ({"orders": (2,)}, "orders"),
    ],
)
def test_chart_errors_name_the_parameter(spec, kw, parameter):
    from demembrane.analyses.stability_chart import stability_chart

    args = {"omega_range": (4.0, 5.0), "ac_max": 0.05, **kw}
    with pytest.raises(InputError) as e:
        stability_chart(spec, 0.1, 0.01, **args)
    assert e.value.parameter == parameter


def test_floquet_test_and_reduction_take_a_spec(spec):
    from demembrane.analyses.floquet import MembraneFloquetTest
    from demembrane.analyses.mathieu import single_mode_reduction

    red = single_mode_reduction(spec, 0.1, 0.01, mode=1)
    assert red == single_mode_reduction(spec.build(), 0.1, 0.01, mode=1)
    g = MembraneFloquetTest(spec, 0.1, 0.01, mode=1, k=1, omega_min=1.6 * red.omega_n)
    assert g(2 * red.omega_n, 0.01) < 0 and g.clear  # inside the principal tongue


def test_analyze_rows_say_where_a_tongue_was_not_traced():
    from demembrane.analyses.tongue import Tongue
    from demembrane.case_analysis.resonances import _tongue_row, tongue_lines

    # nothing traced, and g failed from φac = 0.14 up: not "no instability" (kv = 1e-3
    # here, so the row's volts are the normalised amplitudes)
    t = Tongue(2, 1, 2.0, "period doubling", np.zeros((0, 2)), None, unresolved=(0.14, 0.2))
    row = _tongue_row(t, 0.15, 1.0, 1e-3)
    assert row["uncertain_at_operating_ac"] and row["unresolved_v"] == pytest.approx([0.14, 0.2])
    (line,) = tongue_lines([row])
    assert "not known" in line and "no instability" not in line and "uncertain" in line
    assert not _tongue_row(t, 0.1, 1.0, 1e-3)["uncertain_at_operating_ac"]  # below the band
