"""Beyond the paper: periodic responses, their Floquet stability, and where in the
(Ω, φac) plane the subharmonic resonance of §6 lives — without long simulations.
λ0 = 3, pA/(μH) = 0.1, εΦdc²/(μH²) = 0.01, Φac/Φdc = 0.1 (the paper's §6 case).

Run: python examples/periodic_orbits_and_tongues.py [OUT_DIR]
"""

from __future__ import annotations

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

from demembrane.analyses.floquet import MembraneFloquetTest  # noqa: E402
from demembrane.analyses.frequency_response import frequency_response  # noqa: E402
from demembrane.analyses.mathieu import single_mode_reduction  # noqa: E402
from demembrane.analyses.periodic import periodic_orbit  # noqa: E402
from demembrane.analyses.response import dynamic_membrane  # noqa: E402
from demembrane.analyses.tongue import trace_tongue  # noqa: E402
from demembrane.membrane.dissipation import Damping  # noqa: E402

P, DC, AC = 0.1, 0.1, 0.01


def main(out_dir: str | Path = ".") -> dict:
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    m = dynamic_membrane(3.0)
    red = single_mode_reduction(m, P, DC, mode=1)  # ω1 and its stiffness modulation
    w1 = red.omega_n
    # 1. the harmonic response at Ω = 2ω1 is unstable by period doubling (Fig. 11d)
    orbit = periodic_orbit(m, P, DC, AC, 2 * w1)
    orbit.plot()[0].figure.savefig(out / "orbit_2w1.png", dpi=110)
    # 2. the damped resonance curve around ω1, continued in Ω, with its backbone
    fr = frequency_response(m, P, DC, AC, 2.1, 2.5, 40, damping=Damping(0.02))
    fr.plot().figure.savefig(out / "frequency_response.png", dpi=110)
    # 3. the principal tongue of mode 1, traced by continuation of its boundary
    g = MembraneFloquetTest(m, P, DC, mode=1, k=1, omega_min=0.8 * 2 * w1)
    tongue = trace_tongue(g, 2 * w1, 0.5, 12.0, 0.02, mode=1, k=1)
    return {
        "omega1": w1,
        "orbit_2w1": orbit.to_dict(multipliers=2),
        "peak": fr.bending(),
        "tongue_at_0.01": tongue.width_at(AC),
        "reduction_at_0.01": red.principal_tongue(AC),
        "subharmonic_at_2w1": tongue.contains(2 * w1, AC),
    }


if __name__ == "__main__":
    for k, v in main(sys.argv[1] if len(sys.argv) > 1 else ".").items():
        print(k, v)
