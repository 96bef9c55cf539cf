"""Each example runs, writes its figures, and gives its key numbers."""

import importlib.util
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("matplotlib")
EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def load(name):
    spec = importlib.util.spec_from_file_location(name, EXAMPLES / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def pngs(folder, names):
    for n in names:
        assert (folder / f"{n}.png").stat().st_size > 10_000, n


def test_quickstart():
    res = load("quickstart").main()
    np.testing.assert_allclose(res["omega"], [2.3, 3.7, 5.2, 6.7, 8.2, 9.7, 11.2], atol=0.06)
    assert res["critical_pressure"] == pytest.approx(0.5207, abs=1e-4)
    assert res["response"] == "superharmonic"


def test_equilibrium_shapes(tmp_path):
    res = load("equilibrium_shapes").main(tmp_path, quick=True)
    pngs(tmp_path, ["fig02", "fig03"])
    # "the displacement of the membrane increases with the pressure and voltage" (§3)
    assert np.all(np.diff(res["fig02"]["apex_height_by_voltage"]) > 0)
    assert np.all(np.diff(res["fig02"]["apex_height_by_pressure"]) > 0)
    assert res["fig03"]["rim_stretch2"] == pytest.approx(3.0, rel=1e-14)  # λ2(A) = λ0


def test_modes_paper_section4(tmp_path):
    res = load("modes_paper_section4").main(tmp_path, quick=True)
    pngs(tmp_path, ["fig06", "fig07"])
    # the paper's two-digit values, within its rounding (see tests/regression)
    np.testing.assert_allclose(
        res["fig06"]["omega"], [2.3, 3.7, 5.2, 6.7, 8.2, 9.7, 11.2], atol=0.06
    )


def test_stability_critical(tmp_path):
    res = load("stability_critical").main(tmp_path, quick=True)
    pngs(tmp_path, ["fig04", "fig05"])
    f4 = res["fig04"]
    # the volume-controlled path peaks at the refined critical pressure (a grid point)
    np.testing.assert_allclose(f4["path_peak_pressure"], f4["critical_pressure"], rtol=1e-9)
    assert f4["critical_pressure"][0] == pytest.approx(2 / 3, rel=1e-3)  # ≈ 2/λ0


@pytest.mark.slow
def test_tuning_frequencies(tmp_path):
    res = load("tuning_frequencies").main(tmp_path, quick=True)
    pngs(tmp_path, ["fig08", "fig09"])
    w = res["fig09"]["omega1_lam1.1_phi0"]
    assert w[1] > w[0]  # λ0 = 1.1: ω1 rises with P at low P
    w3 = res["fig09"]["omega1_lam3_phi0"]
    assert w3[1] < w3[0]  # λ0 = 3: it falls


@pytest.mark.slow
def test_response_paper_section6(tmp_path):
    res = load("response_paper_section6").main(tmp_path, quick=True)
    pngs(tmp_path, ["fig10", "fig11"])
    kinds = {tag: d["response"] for tag, d in res["fig11"].items()}
    assert kinds == {"a": "harmonic", "b": "superharmonic", "c": "harmonic", "d": "subharmonic"}
    w = res["fig10"]["natural_frequencies"]
    peaks = res["fig10"]["peaks"]
    for n in (1, 3, 5):  # quick sweep: a 0.24 grid, so within one step of ω_n
        assert peaks[f"amplitude_near_omega{n}"] == pytest.approx(w[n - 1], abs=0.25)


@pytest.mark.slow
def test_experiments_section7(tmp_path):
    res = load("experiments_section7").main(tmp_path, quick=True)
    pngs(tmp_path, ["fig12", "fig13", "fig14"])
    for n, ref in {1: 58.7, 3: 135.1, 5: 211.9}.items():
        assert res["section7"]["hz"][n] == pytest.approx(ref, rel=0.01)
    assert {k: v["response"] for k, v in res["fig13"].items()} == {
        "a": "harmonic",
        "b": "superharmonic",
        "c": "harmonic",
        "d": "subharmonic",
    }
    f1 = [fs[0] for fs in res["section7"]["mass_effect"].values()]
    assert np.all(np.diff(f1) < 0)  # heavier electrodes lower every frequency


@pytest.mark.slow
def test_periodic_orbits_and_tongues(tmp_path):
    res = load("periodic_orbits_and_tongues").main(tmp_path)
    pngs(tmp_path, ["orbit_2w1", "frequency_response"])
    assert res["orbit_2w1"]["loss"] == "period doubling"
    assert res["peak"].mode == 1 and res["peak"].order == 1
    assert res["subharmonic_at_2w1"]
    # the traced tongue and its single-mode (Mathieu) reduction: 1e-4 in Ω at φac = 0.01
    np.testing.assert_allclose(res["tongue_at_0.01"], res["reduction_at_0.01"], atol=1e-4)


@pytest.mark.slow
def test_api_tour():
    # the notebook-style tour of the public API uses `import demembrane as dm` only
    import ast

    tree = ast.parse((EXAMPLES / "api_tour.py").read_text())
    imports = [n for n in ast.walk(tree) if isinstance(n, (ast.Import, ast.ImportFrom))]
    names = {a.name for n in imports if isinstance(n, ast.Import) for a in n.names}
    assert names == {"numpy", "demembrane"}
    assert not [n for n in imports if isinstance(n, ast.ImportFrom)]
    res = load("api_tour").main(quick=True)
    # the paper's two-digit §4 values, within its rounding
    np.testing.assert_allclose(res["omega"], [2.3, 3.7, 5.2, 6.7, 8.2, 9.7, 11.2], atol=0.06)
    # a formula written as the Gent energy steps like the built-in Gent: the same
    # arithmetic up to the order of floating-point operations (round-off, 1e-10 allowed)
    assert res["formula_vs_builtin"] < 1e-10
    assert res["orbit_stable"]
    # the paper's §7 computes 58.7 Hz for mode 1 of VHB 4905 (its mesh; ours agrees to 0.5%)
    assert res["case_hz"][0] == pytest.approx(58.7, rel=5e-3)
