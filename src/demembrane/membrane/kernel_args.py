"""The named tuples that the compiled time step takes (`membrane.stepping.verlet`).

numba passes a named tuple of arrays and scalars as one typed argument at no cost per
call; the classes live here, outside the stepping module, so that the copy of that module
compiled for a formula material (`membrane.integrator`) takes the same types.
"""

from __future__ import annotations

from collections import namedtuple

#: The discretised membrane the kernels read: the ring prestretch λ0 (the boundary value
#: r(1)), the Gauss points' reference radii Rq and weights wq (elements × points), the
#: shape functions Nq (points × p + 1) and their R-derivatives dNq (elements × points ×
#: p + 1), the order p, the dof maps dof_r, dof_z (−1 where fixed), the bandwidth u of K
#: and M, and dN0, the shape-function derivatives at R = 0 (for the apex stretch r'(0)).
MeshArrays = namedtuple(
    "MeshArrays", ["lam0", "Rq", "wq", "Nq", "dNq", "p", "dof_r", "dof_z", "u", "dN0"]
)

#: Maxwell branches as given: the equilibrium network's modulus factor, the branch moduli
#: μ_b and relaxation times τ_b, and the inelastic stretches ξ1, ξ2 (branches × elements ×
#: points), overwritten with the final ones (`membrane.maxwell`).
MaxwellState = namedtuple("MaxwellState", ["eq_factor", "mus", "taus", "xi1", "xi2"])

#: The branches while stepping: w = ξ⁻² per branch and point, cs = 1/(6τ_b), and the
#: stretches Lo1, Lo2 of the last force call (the start of the next Heun step).
Branches = namedtuple("Branches", ["eq_factor", "mus", "cs", "w1", "w2", "Lo1", "Lo2"])

#: Rayleigh damping C = αM + βK₀ and the implicit kick of damped Verlet,
#: (M + ½dt C) v' = M v½ − ½dt f': `damped`, the factor U (transposed, with the
#: reciprocals dU of its diagonal) of M + ½dt C (`membrane.mass.cholesky_factor`), and M
#: and C in full band form, u sub-diagonals.
DampedKick = namedtuple("DampedKick", ["damped", "U", "dU", "u", "M", "C"])

#: Loads of a trajectory at every step k (t = k·dt): P[k], phi[k].
LoadSamples = namedtuple("LoadSamples", ["P", "phi"])

#: What a trajectory records: the apex height z(0) and stretch r'(0) at every step, and x
#: and v every `sample_every` steps.
Recording = namedtuple("Recording", ["apex", "stretch", "sample_every", "samples", "vsamples"])

#: Scratch arrays of a trajectory (nodal fields and forces, and n-vectors).
TrajectoryWork = namedtuple("TrajectoryWork", ["r", "z", "Fr", "Fz", "f", "tmp", "rhs", "vnew"])

#: The tangent vectors of a period map (rows of dX, dV, with dA their accelerations),
#: carried through the steps by the variational equations (`membrane.tangents`), and what
#: they need: K in band form (banded products) or dense (Kd, dense products; each assembled
#: by `stepping.force_tangent` for its own use), Ŵ at the Gauss points, the residual and
#: nodal fields of the tangent evaluation, M⁻¹ and C (dense), and the transposed kick
#: matrices B1ᵀ, B2ᵀ of v' = B1 v½ − B2 f'; `banded` to use K, C and M in band form instead
#: (`membrane.tangents`; the dense matrices are then empty).  A trajectory passes None.
Tangents = namedtuple(
    "Tangents",
    [
        "on",
        "dX",
        "dV",
        "dA",
        "K",
        "Kd",
        "hat",
        "f",
        "r",
        "z",
        "Minv",
        "C",
        "B1t",
        "B2t",
        "damped",
        "banded",
    ],
)
