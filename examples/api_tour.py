# %% [markdown]
# # A tour of the public API
#
# Everything here is `import demembrane as dm` and `dm.*` names: one calling convention,
# the membrane first (a `Membrane` or a picklable `MembraneSpec`), then the loads,
# normalised as in docs/model.md (P = pA/(μH), φ = Φ/(H√(μ/ε)), Ω in √(μ/ρ)/A), then
# keyword-only options.  Run it as a script, or cell by cell in a notebook.

# %%
import numpy as np

import demembrane as dm


def main(quick: bool = True) -> dict:
    out = {}

    # %% [markdown]
    # ## The membrane and its statics (paper §§3–4)
    # λ0 = 3, neo-Hookean, on the static mesh; P = 0.1 and φ² = 0.01 as in the paper's §4.

    # %%
    spec = dm.MembraneSpec(3.0, dm.neo_hookean(), mesh=dm.MeshSpec.named("static"))
    eq = dm.solve_equilibrium(spec, 0.1, 0.1)
    modes = dm.natural_modes(eq, count=7)
    out["omega"] = modes.omega
    print("ω1…ω7 =", np.round(modes.omega, 3))  # the paper: 2.3, 3.7, 5.2, 6.7, 8.2, 9.7, 11.2

    crit = dm.critical_pressure(spec, 0.0)
    out["critical_pressure"] = crit.pressure
    print(f"critical pressure at φ = 0: P = {crit.pressure:.5f}")

    tuning = dm.tune(spec, [0.05], [0.0, 0.05], prestretches=[2.0, 3.0])
    out["tuning"] = tuning.to_xarray()
    omega1 = np.squeeze(out["tuning"]["omega"].values)  # (λ0, φ)
    print("ω1 at P = 0.05, λ0 = 2, 3 (rows) and φ = 0, 0.05 (columns):", np.round(omega1, 4))

    # %% [markdown]
    # ## A material by formula, in the statics and the dynamics
    # The Gent energy written out agrees with the built-in `dm.gent`.

    # %%
    formula = dm.Material.from_expression("-0.5*jm*log(1 - (I1 - 3)/jm)", jm=97.2)
    dyn = dm.MembraneSpec(3.0, formula, mesh="dynamics")
    builtin = dm.MembraneSpec(3.0, dm.gent(97.2), mesh="dynamics")
    duration = 20.0 if quick else 200.0
    a = dm.respond(dyn, 0.1, 0.1, 0.01, 2.0, duration)
    b = dm.respond(builtin, 0.1, 0.1, 0.01, 2.0, duration)
    out["formula_vs_builtin"] = float(
        np.max(np.abs(a.trajectory.apex_height - b.trajectory.apex_height))
    )
    print(f"formula vs built-in Gent, apex history: max difference {out['formula_vs_builtin']:.1e}")

    # %% [markdown]
    # ## Periodic orbits and their stability (paper §6)

    # %%
    orbit = dm.periodic_orbit(builtin, 0.1, 0.1, 0.01, 2.0, damping=dm.Damping(0.02))
    out["orbit_stable"] = orbit.stable
    print(f"periodic orbit at Ω = 2: amplitude {orbit.amplitude:.5f}, stable: {orbit.stable}")

    # %% [markdown]
    # ## A case in physical units (paper §7)
    # A preset case gives a `Setup`: the membrane spec, loads, damping, all normalised.

    # %%
    case = dm.load_case("vhb4905")
    setup = case.to_setup("static")
    eq_case = dm.solve_equilibrium(setup.membrane, setup.loads.pressure, setup.loads.voltage)
    si = dm.to_si(dm.natural_modes(eq_case, count=5).to_xarray(), case.scales)
    out["case_hz"] = si["omega"].values / (2 * np.pi)  # ω in rad/s
    print("VHB 4905 modes (Hz):", np.round(out["case_hz"], 1))  # the paper: 58.7, 135.1, 211.9
    return out


if __name__ == "__main__":
    main(quick=False)
