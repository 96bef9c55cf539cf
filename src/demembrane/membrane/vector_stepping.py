"""Velocity Verlet in NumPy: the same steps as the compiled `stepping.verlet`, for a short
trajectory in a one-off command.

A `demembrane respond` of a few thousand steps spends seconds compiling the time stepper
on its first run and a few milliseconds stepping; here each step is a vectorised residual
(`Membrane.residual` within `materials.point.vectorised_kernels`, ~0.1 ms on the dynamics
mesh) and a dense solve with M (or M + ½dt C), so the run needs neither numba nor a
compilation.  The steps are those of `stepping.verlet` (see there), elastic, undamped or
with Rayleigh damping C (band form); the results agree with the compiled ones to
round-off (the same sums in another order).  Maxwell branches are compiled only.
"""

from __future__ import annotations

import numpy as np

from .kernel_args import Recording


def _dense(band: np.ndarray, u: int) -> np.ndarray:
    """The dense matrix of a symmetric band matrix (``band[u + i − j, j] = A_ij``)."""
    n = band.shape[1]
    A = np.zeros((n, n))
    for d in range(-u, u + 1):
        i = np.arange(max(0, -d), min(n, n - d))
        A[i, i + d] = band[u - d, i + d]
    return A


def trajectory(membrane, damping, x, v, dt, P, phi, sample_every, progress=None):
    """Step (x, v) in place under P[k], φ[k] at t = k·dt (`Integrator.trajectory`'s
    contract): returns (steps done, `Recording`), fewer steps than len(P) − 1 if a state
    became inadmissible (x is then that state).  `damping` is C in band form or None."""
    n, u = membrane.n_dof, membrane.bandwidth
    nsteps = P.size - 1
    every = int(sample_every)
    samples = np.empty((nsteps // every + 1, n))
    rec = Recording(np.empty(nsteps + 1), np.empty(nsteps + 1), every, samples, samples.copy())
    M = _dense(membrane.mass(), u)
    C = _dense(np.asarray(damping), u) if damping is not None else None
    Minv = np.linalg.inv(M)
    kick = np.linalg.inv(M + 0.5 * dt * C) if C is not None else None
    dN0 = membrane.mesh.dN_nodes[0, 0]
    p = membrane.order
    f = membrane.residual(x, P[0], phi[0])
    if not np.all(np.isfinite(f)):
        return 0, rec
    a = -Minv @ (f + C @ v) if C is not None else -Minv @ f
    done = nsteps
    for k in range(nsteps + 1):
        r = membrane.fields(x)[0]
        rec.apex[k] = x[0]
        rec.stretch[k] = float(dN0 @ r[: p + 1])
        if k % every == 0:
            rec.samples[k // every] = x
            rec.vsamples[k // every] = v
        if k == nsteps:
            break
        vh = v + 0.5 * dt * a
        x += dt * vh
        f = membrane.residual(x, P[k + 1], phi[k + 1])
        if not np.all(np.isfinite(f)):
            v[:] = vh  # as the compiled step leaves it
            done = k
            break
        if kick is not None:  # (M + ½dt C) v' = M v½ − ½dt f'
            vn = kick @ (M @ vh - 0.5 * dt * f)
            a = 2.0 * (vn - vh) / dt
        else:
            a = -Minv @ f
            vn = vh + 0.5 * dt * a
        v[:] = vn
        if progress is not None and (k + 1) % max(1, nsteps // 100) == 0:
            progress(k + 1, nsteps)
    if progress is not None:
        progress(done, nsteps)
    return done, rec
