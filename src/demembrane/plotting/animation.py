"""An animation of one mode of the whole spectrum oscillating about the inflated shape.

Frame j shows the surface of `plotting.spectrum.plot_mode_surface` with the displacement
multiplied by sin(2πj/frames), one period in all (so the file loops).  .gif is written by
matplotlib's PillowWriter (pillow comes with matplotlib), .mp4 by its FFMpegWriter with
the ffmpeg of imageio-ffmpeg (``pip install 'demembrane[animate]'``) or one on PATH.
"""

from __future__ import annotations

import os
import shutil
import tempfile
from pathlib import Path

import numpy as np

from ..errors import InputError
from .base import require_matplotlib

#: The file types an animation is written as, and their writers.
ANIMATION_FORMATS = (".gif", ".mp4")
#: Bounds on the number of frames of one period.
MAX_FRAMES = 600
#: Angles θ sampled around the ring in each frame (fewer than a still figure: speed).
THETA_SAMPLES = 73


def ffmpeg_executable() -> str | None:
    """The ffmpeg of imageio-ffmpeg when installed, else ffmpeg on PATH, else None."""
    try:
        import imageio_ffmpeg

        return imageio_ffmpeg.get_ffmpeg_exe()
    except (ImportError, RuntimeError):
        return shutil.which("ffmpeg")


def check_animation_path(path, name: str = "path") -> Path:
    """`path` if an animation can be written there (checked before any work): it ends in
    .gif or .mp4, its folder exists and is writable, matplotlib is installed, and for .mp4
    an ffmpeg is found.  Otherwise a one-line `InputError` naming `name`."""
    p = Path(path)
    if p.suffix.lower() not in ANIMATION_FORMATS:
        raise InputError(f"{name} must end in .gif or .mp4, got {str(path)!r}", parameter=name)
    if p.is_dir():
        raise InputError(f"{name} {path}: is a folder; name a file", parameter=name)
    folder = p.absolute().parent
    if not folder.is_dir():
        raise InputError(f"{name} {path}: the folder {str(folder)!r} does not exist")
    if not os.access(folder, os.W_OK | os.X_OK):
        raise InputError(f"{name} {path}: cannot write in the folder {str(folder)!r}")
    require_matplotlib(f"{name} (an animation)")
    if p.suffix.lower() == ".mp4" and ffmpeg_executable() is None:
        raise InputError(
            f"{name} {path}: writing .mp4 needs ffmpeg, which is not found: pip install "
            "'demembrane[animate]' (imageio-ffmpeg), or write a .gif",
            parameter=name,
        )
    return p


def _check_timing(frames, fps):
    if isinstance(frames, bool) or not isinstance(frames, (int, np.integer)):
        raise InputError(f"frames must be an integer, got {frames!r}", parameter="frames")
    if not 2 <= frames <= MAX_FRAMES:
        raise InputError(f"frames must be from 2 to {MAX_FRAMES}, got {frames}", parameter="frames")
    if isinstance(fps, bool) or not isinstance(fps, (int, float)) or not 0 < fps <= 120:
        raise InputError(f"fps must be a number in (0, 120], got {fps!r}", parameter="fps")


def animate_mode(spectrum, i, path, frames: int = 24, fps: float = 12, amplitude=None, dpi=90):
    """Write an animation of mode i (a position in the spectrum's list) to `path` (.gif or
    .mp4): the inflated shape with the mode's displacement × sin(2πj/frames), frame j, one
    period; largest displacement `amplitude` (units A, default 0.15 of the ring radius);
    coloured by the normal displacement as `plot_mode_surface`.  Returns the path."""
    from .spectrum import check_mode_index

    path = check_animation_path(path)
    i = check_mode_index(spectrum, i)
    _check_timing(frames, fps)
    fig, update = _figure(spectrum, i, amplitude, frames)
    _write(fig, update, frames, fps, dpi, path)
    return path


def _figure(spectrum, i, amplitude, frames):
    """A figure (not pyplot's) with the fixed axes of mode i, and the frame update."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    from .spectrum import draw_surface, frame_axes, mode_title

    fig = Figure(figsize=(6.6, 4.6))
    FigureCanvasAgg(fig)
    ax = fig.add_subplot(projection="3d")
    theta = np.linspace(0.0, 2 * np.pi, THETA_SAMPLES)
    limit = frame_axes(ax, spectrum, i, theta, amplitude)
    artists, mappable, label = draw_surface(ax, spectrum, i, theta, amplitude, 0.0, limit)
    fig.colorbar(mappable, ax=ax, shrink=0.6, pad=0.14, label=label)
    ax.set_title(mode_title(spectrum, i), fontsize="small")
    drawn = list(artists)

    def update(j):
        for a in drawn:
            a.remove()
        phase = float(np.sin(2 * np.pi * j / frames))
        drawn[:] = draw_surface(ax, spectrum, i, theta, amplitude, phase, limit)[0]
        return drawn

    return fig, update


def _write(fig, update, frames, fps, dpi, path: Path):
    """Render the frames with the writer of `path`'s type, to a temporary sibling that
    is renamed when complete (a failed run leaves no half-written file)."""
    import matplotlib as mpl
    from matplotlib import animation

    fd, tmp = tempfile.mkstemp(
        dir=path.absolute().parent, prefix=f".{path.name}.", suffix=path.suffix
    )
    os.close(fd)
    try:
        anim = animation.FuncAnimation(fig, update, frames=frames, blit=False)
        if path.suffix.lower() == ".gif":
            anim.save(tmp, writer=animation.PillowWriter(fps=fps), dpi=dpi)
        else:
            with mpl.rc_context({"animation.ffmpeg_path": ffmpeg_executable()}):
                anim.save(tmp, writer=animation.FFMpegWriter(fps=fps), dpi=dpi)
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)
