"""The whole spectrum's outputs from Python: the ladder and 3D surface figures, the
animation (.gif, .mp4 when ffmpeg is found) and the .vtu export for ParaView."""

import numpy as np
import pytest

import demembrane as dm
from demembrane.errors import InputError

pytest.importorskip("matplotlib")
import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from demembrane.plotting import animation as anim  # noqa: E402
from demembrane.plotting.spectrum import plot_ladder, plot_mode_surface  # noqa: E402


@pytest.fixture(scope="module")
def spectrum():
    """The paper's §4 case (λ0 = 3, P = 0.1, φ = 0.1), three modes per family, n ≤ 3."""
    eq = dm.solve_equilibrium(dm.Membrane(3.0), 0.1, 0.1)
    return dm.mode_spectrum(eq, harmonics="0:3", count=3)


def test_ladder_draws_every_mode_and_the_complete_level(spectrum):
    ax = plot_ladder(spectrum)
    drawn = np.concatenate([c.get_offsets()[:, 1] for c in ax.collections if len(c.get_offsets())])
    assert sorted(drawn) == pytest.approx(sorted(spectrum.omega), rel=0, abs=0)
    dashed = [line for line in ax.get_lines() if line.get_linestyle() == "--"]
    assert len(dashed) == 1 and dashed[0].get_ydata()[0] == spectrum.complete_below
    labels = {t.get_text() for t in ax.get_legend().get_texts()}
    assert {"out-of-plane", "radial", "torsional", "mixed"} <= labels
    plt.close("all")


def test_mode_surface_returns_3d_axes(spectrum):
    for mode in [(1, 1), (2, 1), (2, 1, "in"), (0, 1), (0, 1, "torsion")]:
        ax = spectrum.plot(mode=mode)
        assert ax.name == "3d" and f"n = {mode[0]}, k = {mode[1]}" in ax.get_title()
        plt.close("all")
    ax = spectrum.plot()
    assert ax.name != "3d"
    plt.close("all")


def test_mode_surface_amplitude_and_bad_axes(spectrum):
    i = spectrum.select(2, 1)
    ax = plot_mode_surface(spectrum, i, amplitude=0.3)
    # the largest displacement is the amplitude asked for: the title states the scale c,
    # and c times the peak of the unscaled shape is 0.3 (to the title's 3 digits)
    c = float(ax.get_title().split("×")[-1].rstrip(")"))
    u = spectrum.shapes[i]
    peak = np.max(np.maximum(np.hypot(u[0], u[2]), np.abs(u[1])))
    assert c * peak == pytest.approx(0.3, rel=5e-3)
    plt.close("all")
    _, flat = plt.subplots()
    with pytest.raises(InputError, match="3D axes"):
        plot_mode_surface(spectrum, i, ax=flat)
    with pytest.raises(InputError, match="from 0 to"):
        plot_mode_surface(spectrum, len(spectrum))
    plt.close("all")


def test_gif_has_frames(spectrum, tmp_path):
    from PIL import Image

    path = spectrum.animate(tmp_path / "m.gif", mode=(2, 1), frames=4, fps=8)
    with Image.open(path) as im:
        assert im.n_frames == 4 and im.size[0] > 100
        first = np.asarray(im.convert("RGB"), float)
        im.seek(1)
        second = np.asarray(im.convert("RGB"), float)
    assert np.abs(first - second).max() > 0  # the mode moves between frames


def test_mp4_written_when_ffmpeg_is_found(spectrum, tmp_path):
    if anim.ffmpeg_executable() is None:
        pytest.skip("no ffmpeg (pip install 'demembrane[animate]')")
    path = spectrum.animate(tmp_path / "m.mp4", mode=(1, 1), frames=3)
    assert path.stat().st_size > 1000 and path.read_bytes()[4:8] == b"ftyp"


def test_animation_refuses_before_work(spectrum, tmp_path, monkeypatch):
    with pytest.raises(InputError, match=r"\.gif or \.mp4"):
        spectrum.animate(tmp_path / "m.avi", mode=(1, 1))
    with pytest.raises(InputError, match="not in the spectrum"):
        spectrum.animate(tmp_path / "m.gif", mode=(7, 1))
    with pytest.raises(InputError, match="frames"):
        spectrum.animate(tmp_path / "m.gif", mode=(1, 1), frames=1)
    monkeypatch.setattr(anim, "ffmpeg_executable", lambda: None)
    with pytest.raises(InputError, match=r"demembrane\[animate\]"):
        spectrum.animate(tmp_path / "m.mp4", mode=(1, 1))
    assert list(tmp_path.iterdir()) == []


def _cylindrical(points, vectors):
    """Vectors (P × 3) at points in (e_r, e_θ, e_z) components, and θ of each point."""
    theta = np.arctan2(points[:, 1], points[:, 0])
    c, s = np.cos(theta), np.sin(theta)
    ur = c * vectors[:, 0] + s * vectors[:, 1]
    ut = -s * vectors[:, 0] + c * vectors[:, 1]
    return np.stack([ur, ut, vectors[:, 2]], axis=1), theta


def test_vtu_round_trip(spectrum, tmp_path):
    meshio = pytest.importorskip("meshio")
    samples = 36
    path = spectrum.to_vtu(tmp_path / "s.vtu", theta_samples=samples)
    m = meshio.read(path)
    eq = spectrum.equilibrium
    nodes = len(eq.R)
    assert len(m.points) == 1 + (nodes - 1) * samples  # one apex point, rings of the rest
    names = [k for k in m.point_data if k.startswith("mode_")]
    assert len(names) == len(spectrum) == len(set(names))
    assert np.allclose(m.field_data["omega"], spectrum.omega, rtol=1e-15, atol=0)
    assert m.field_data["complete_below"][0] == spectrum.complete_below
    ring = 1 + np.arange(samples)  # the points of node 1 (the first off the apex)
    rings = slice(1, None)
    pts = m.points[rings]
    r_node = np.repeat(np.arange(1, nodes), samples)

    # n = 0 (r–z) mode 1: axisymmetric — the same (u_r, u_θ, u_z) at every angle of a ring
    i0 = spectrum.select(0, 1)
    u, _ = _cylindrical(pts, m.point_data["mode_n0_k1_out"][rings])
    want = spectrum.shapes[i0][:, r_node].T
    # tolerance: points are written as float64 and rotated back by θ from atan2 (1e-12)
    assert np.allclose(u, want, rtol=0, atol=1e-12)

    # n = 2, in-plane k = 1: u_r and u_z ∝ cos 2θ, u_θ ∝ sin 2θ at every ring
    i2 = spectrum.select(2, 1, "in")
    u, theta = _cylindrical(pts, m.point_data["mode_n2_k1_in"][rings])
    shape = spectrum.shapes[i2][:, r_node]
    expect = np.stack(
        [shape[0] * np.cos(2 * theta), shape[1] * np.sin(2 * theta), shape[2] * np.cos(2 * theta)],
        axis=1,
    )
    assert np.allclose(u, expect, rtol=0, atol=1e-12)
    assert np.abs(shape[0]).max() > 0.1  # a real test: the mode moves in r
    # the apex point is single valued: δx = 0 there for n = 2
    assert np.abs(m.point_data["mode_n2_k1_in"][0]).max() < 1e-12
    assert m.points[ring].shape == (samples, 3)
    assert np.allclose(m.point_data["stretch1"][rings], np.repeat(eq.stretch1[1:], samples))


def test_vtu_refuses_bad_input(spectrum, tmp_path):
    pytest.importorskip("meshio")
    with pytest.raises(InputError, match=r"\.vtu"):
        spectrum.to_vtu(tmp_path / "s.vtk")
    with pytest.raises(InputError, match="theta_samples"):
        spectrum.to_vtu(tmp_path / "s.vtu", theta_samples=3)


def test_html_has_one_row_per_mode_and_says_where_it_is_complete(spectrum):
    html = spectrum._repr_html_()
    assert html.count("<tr><td>") == len(spectrum)
    assert f"complete below ω = {spectrum.complete_below:.6g}" in html
