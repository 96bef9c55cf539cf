"""The critical voltage of the §7 VHB 4905 membrane at a small pressure (0.5–10 Pa).

At λ0 = 3.5565396 and a pressure of a few pascals the membrane is nearly flat, and its
voltage path at fixed pressure ends in a sharp fold just below the flat membrane's loss of
tension (φ = √(1 − λ0⁻⁶)/λ0, 3508 V).  A long continuation step used to overshoot that
fold and land on the nearly flat, compressed branch past it (every harmonic's ω² ≈ −3000
there), which the harmonic watch took for a bifurcation its refinement could not follow
("the voltage path could not be followed inside the bracket").  The continuation now
refuses a step whose chord is not one smooth arc (`solvers.continuation._smooth_step`),
so the fold is reached: it is the first instability, every other family still stiff there.
"""

import numpy as np
import pytest

import demembrane as dm
from demembrane.analyses.bifurcation import lowest_omega_squared
from demembrane.membrane import as_membrane
from demembrane.membrane.harmonics import RZ

PRESSURES_PA = (0.5, 1.0, 3.0, 5.0, 7.0, 10.0)
LAMBDA0 = 3.5565396


@pytest.fixture(scope="module")
def criticals():
    case = dm.load_case("vhb4905").with_values(prestretch=LAMBDA0)
    m = as_membrane(case.to_setup().membrane)
    s = case.scales
    out = []
    for p in PRESSURES_PA:
        P = float(s.to_pressure(p))
        out.append((P, dm.critical_voltage(m, P)))
    return m, s, out


@pytest.mark.slow
def test_found_and_continuous_in_pressure(criticals):
    m, s, out = criticals
    volts = np.array([float(s.from_voltage(c.voltage)) for _, c in out])
    assert all(c.kind == "fold" and c.harmonic == 0 for _, c in out)
    # neighbouring values differ by 0.8–2 % (3447, 3421, 3354, 3307, 3269, 3219 V): 3 %
    # bounds that, where a jump to another branch moves it by ~10 % (the old failure's
    # bracket began at 3143 V)
    rel = np.abs(np.diff(volts)) / volts[1:]
    assert np.all(rel < 0.03)
    # smooth: Φc falls with p and its slope (−52, −33, −23, −19, −16 V/Pa) rises
    # monotonically into the 10 Pa value; a kink from a branch jump breaks either
    slopes = np.diff(volts) / np.diff(PRESSURES_PA)
    assert np.all(slopes < 0) and np.all(np.diff(slopes) > 0)
    # p → 0: just below the flat membrane's loss of tension (1.7 % at 0.5 Pa)
    flat = float(s.from_voltage(np.sqrt(1 - LAMBDA0**-6) / LAMBDA0))
    assert volts[0] < flat and (flat - volts[0]) / flat < 0.03


@pytest.mark.slow
@pytest.mark.parametrize("i", range(len(PRESSURES_PA)))
def test_the_fold_is_the_first_instability(criticals, i):
    m, _, out = criticals
    P, c = out[i]
    phi = c.voltage
    # the r–z family's lowest ω² vanishes at the refined fold (1e-15–1e-14 measured; the
    # fold is refined to 1e-10 in the load, where ω² ~ √Δφ would still be ~1e-5 relative)
    assert abs(lowest_omega_squared(m, c.x, P, phi, 0, RZ)) < 1e-8
    # every other family is still stiff there: n = 1 lowest, 0.046 at 0.5 Pa to 0.20 at
    # 10 Pa (μ/(ρA²)), far above the refinement's round-off
    others = [lowest_omega_squared(m, c.x, P, phi, n, "full") for n in range(1, 9)]
    assert min(others) > 0.01
    assert lowest_omega_squared(m, c.x, P, phi, 0, "torsion") > 0.01
    # an independent route, by loading at fixed voltage: stable on the near side, with the
    # r–z ω² positive (~0.01 at 1e-4 below: ω² ∝ √Δφ), and no stable state past it
    below = dm.solve_equilibrium(m, P, phi * (1 - 1e-4), harmonics="0:8")
    assert below.stable and below.unstable_harmonics == ()
    assert lowest_omega_squared(m, below.x, P, phi * (1 - 1e-4), 0, RZ) > 1e-3
    with pytest.raises(dm.NoEquilibriumError):
        dm.solve_equilibrium(m, P, phi * (1 + 1e-4), harmonics="0:8")
