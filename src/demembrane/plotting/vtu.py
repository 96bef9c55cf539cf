"""The whole spectrum for ParaView: the revolved equilibrium surface with every mode as
point data, written as VTK unstructured grid (.vtu) by meshio (``pip install
'demembrane[export]'``).

The surface is the equilibrium r(R), z(R) at the nodes R revolved at `theta_samples`
angles θ = 2πj/samples (not repeated at 2π): one point at the apex, quadrilaterals
between neighbouring rings and a fan of triangles about the apex.  Coordinates in units A.

Point data: for each mode ``mode_n{n}_k{k}_{out|in|torsion}`` (k within its (n, kind))
the vector δx = u_r cos nθ e_r + u_θ sin nθ e_θ + u_z cos nθ e_z in x, y, z, unscaled (the
shapes' normalisation ∫₀¹ |u|² dR = 1, units A; use ParaView's Warp By Vector with any
scale); ``R``, ``stretch1`` and ``stretch2`` (λ1, λ2) and ``true_field`` of the
equilibrium.  At the apex, where every θ meets, δx is its mean over θ (exact for the
regular shapes: u_r = u_θ = 0 there for n ≠ 1, u_θ = −u_r for n = 1, making δx single
valued).

Field data (added to meshio's file, whose VTU writer leaves it out): ``omega`` (every
mode in order, units √(μ/ρ)/A), ``harmonic``, ``index``, ``multiplicity``,
``omega_<name>`` for each mode, and ``complete_below`` (every mode with ω below it is in
the file).
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

import numpy as np

from ..errors import InputError
from .revolve import cylindrical_field, mode_name, surface_points, to_cartesian

#: Angles θ around the ring in the exported surface, by default.
THETA_SAMPLES = 72


def require_meshio():
    """Raise `InputError` naming the install command when meshio cannot be imported."""
    try:
        import meshio  # noqa: F401
    except ImportError:
        raise InputError(
            "writing .vtu needs meshio, which is not installed: pip install 'demembrane[export]'"
        ) from None


def revolved_mesh(eq, theta_samples: int = THETA_SAMPLES):
    """The points (P × 3) and cells (quads, triangles) of the revolved surface, and the
    angle θ of each node ring; point 0 is the apex, point 1 + (node − 1)·S + j the node's
    ring at angle j."""
    theta = 2 * np.pi * np.arange(theta_samples) / theta_samples
    xyz = surface_points(eq, theta)  # (3, nodes, S)
    rings = len(eq.R) - 1
    points = np.vstack([xyz[:, 0, 0], xyz[:, 1:, :].reshape(3, -1).T])
    j = np.arange(theta_samples)
    nxt = (j + 1) % theta_samples
    tri = np.stack([np.zeros_like(j), 1 + j, 1 + nxt], axis=1)
    a = 1 + np.arange(rings - 1)[:, None] * theta_samples
    quad = np.stack(
        [a + j, a + theta_samples + j, a + theta_samples + nxt, a + nxt], axis=-1
    ).reshape(-1, 4)
    return points, [("triangle", tri), ("quad", quad)], theta


def _nodal_to_points(values, theta_samples):
    """Nodal values of the axisymmetric state (nodes,) → one per point."""
    values = np.asarray(values, float)
    return np.concatenate([values[:1], np.repeat(values[1:], theta_samples)])


def _mode_points(spectrum, i, theta):
    """Mode i's displacement (P × 3, x y z) at the points of `revolved_mesh`."""
    d = to_cartesian(cylindrical_field(spectrum, i, theta), theta)  # (3, nodes, S)
    apex = d[:, 0, :].mean(axis=1)
    return np.vstack([apex, d[:, 1:, :].reshape(3, -1).T])


def spectrum_mesh(spectrum, theta_samples: int = THETA_SAMPLES, field_data=None):
    """The `meshio.Mesh` of a `ModeSpectrum` (see the module); `field_data` adds entries
    (name → array), e.g. the frequencies in Hz of a case."""
    import meshio

    eq = spectrum.equilibrium
    points, cells, theta = revolved_mesh(eq, theta_samples)
    data = {
        name: _nodal_to_points(getattr(eq, name), theta_samples)
        for name in ("R", "stretch1", "stretch2", "true_field")
    }
    names = [mode_name(spectrum, i) for i in range(len(spectrum.omega))]
    for i, name in enumerate(names):
        data[name] = _mode_points(spectrum, i, theta)
    fields = {
        "omega": np.asarray(spectrum.omega, float),
        "harmonic": np.asarray(spectrum.harmonic, float),
        "index": np.asarray(spectrum.index, float),
        "multiplicity": np.asarray(spectrum.multiplicity, float),
        "complete_below": np.array([spectrum.complete_below], float),
    }
    fields |= {f"omega_{name}": np.array([w], float) for name, w in zip(names, spectrum.omega)}
    fields |= {k: np.atleast_1d(np.asarray(v, float)) for k, v in (field_data or {}).items()}
    return meshio.Mesh(points, cells, point_data=data, field_data=fields)


def _add_field_data(path, fields: dict):
    """Add `fields` as the grid's <FieldData> (ascii Float64 arrays) to the .vtu meshio
    wrote at `path`: meshio 5 reads FieldData but its VTU writer leaves it out."""
    import xml.etree.ElementTree as ET

    tree = ET.parse(path)
    grid = tree.getroot().find("UnstructuredGrid")
    block = ET.Element("FieldData")
    for name, values in fields.items():
        values = np.atleast_1d(np.asarray(values, float))
        array = ET.SubElement(
            block,
            "DataArray",
            type="Float64",
            Name=name,
            NumberOfTuples=str(len(values)),
            format="ascii",
        )
        array.text = " ".join(repr(float(v)) for v in values)
    grid.insert(0, block)
    tree.write(path, xml_declaration=True, encoding="utf-8")


def write_vtu(spectrum, path, theta_samples: int = THETA_SAMPLES, field_data=None) -> Path:
    """Write a `ModeSpectrum` to `path` (.vtu) for ParaView (see the module): the surface
    revolved at `theta_samples` angles (≥ 8) with every mode as point data.  Written to
    a temporary sibling and renamed.  Returns the path."""
    path = Path(path)
    if path.suffix.lower() != ".vtu":
        raise InputError(f"path must end in .vtu, got {str(path)!r}", parameter="path")
    if isinstance(theta_samples, bool) or not isinstance(theta_samples, (int, np.integer)):
        raise InputError(
            f"theta_samples must be an integer, got {theta_samples!r}", parameter="theta_samples"
        )
    if not 8 <= theta_samples <= 3600:
        raise InputError(
            f"theta_samples must be from 8 to 3600, got {theta_samples}", parameter="theta_samples"
        )
    require_meshio()
    mesh = spectrum_mesh(spectrum, int(theta_samples), field_data)
    path.absolute().parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.absolute().parent, prefix=f".{path.name}.", suffix=".vtu")
    os.close(fd)
    try:
        mesh.write(tmp, file_format="vtu")
        _add_field_data(tmp, mesh.field_data)
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)
    return path
