"""The explorer's page (Panel): the controls, the live views and their wiring.

One `Page` per browser session.  A change of any control updates the `Explorer`, takes a
`Snapshot` (the equilibrium and spectrum, ~30–40 ms) and fills the fast views at once;
the background views (`explore.background`) are cancelled and restarted for the new
inputs.  An infeasible input shows the library's one-line message under its control and
in the status line; the page keeps answering.  The css classes of the elements are the
contract of the browser tests (tests/browser).
"""

from __future__ import annotations

import math
import time

import panel as pn
from panel.io.state import set_curdoc

from ..cases.load import preset_names
from ..cases.schema import MODEL_PARAMS, MODELS
from . import exports, surface
from .background import Background
from .controls import BY_KEY, CONTROLS, MODEL_LABELS, Explorer
from .figures import Figures, Units
from .snapshot import Snapshot, take
from .solver import LIMIT_S, FastSolver
from .spectrum_table import spectrum_table
from .text import TextPane
from .units_switch import LOADS, from_shown, shown_control

#: The figures and the table are sent this long after f1, ms: the browser renders the
#: new f1 first (sent together, f1 waited ~150 ms for the figures' redraw; measured).
VIEWS_DELAY_MS = 150
#: A solve still running this long after a change empties the views (ms).
PENDING_MS = 250
#: The animation of a mode: frames per second of the page, seconds per cycle.
FRAME_MS = 100
CYCLE_S = 1.6


class Page:
    """The page of one session, for the case `spec` (a preset name or a case file)."""

    def __init__(self, spec: str, initial=None):
        self.spec = spec
        self.explorer = Explorer.from_case(spec)
        self._spec_name = self.explorer.name  # the case the server was started with
        self.units = Units(False)
        self.figures = Figures()
        self.shot = None
        self.scales = None
        self._quiet = False  # set while the page itself moves the controls
        self._mode = None
        self._t0 = time.perf_counter()
        self._seq = self._shown = 0
        self._last_key = None  # the control changed last: where a message goes by default
        self._doc = pn.state.curdoc
        self._build_widgets()
        self.background = Background(self)
        self.solver = FastSolver(self._deliver)
        self._show(0, take(self.explorer) if initial is None else initial)

    # ---- widgets -------------------------------------------------------------------
    def _build_widgets(self):
        self.controls, self.errors = {}, {}
        for c in CONTROLS:
            value = self.explorer.values.get(c.key)
            w = pn.widgets.EditableFloatSlider(
                name=c.label,
                start=c.low,
                end=c.high,
                step=c.step,
                value=0.0 if value is None else float(value),
                css_classes=["dm-control", f"dm-control-{c.key}"],
                width=300,
            )
            w.param.watch(lambda e, key=c.key: self._on_control(key, e.new), "value")
            self.controls[c.key] = w
            self.errors[c.key] = TextPane(f"dm-error-{c.key}", "color:#b00020", width=300)
        names = preset_names()
        if self.explorer.name not in names:
            names = [self.explorer.name, *names]
        self.preset = pn.widgets.Select(
            name="case",
            options=names,
            value=self.explorer.name,
            css_classes=["dm-preset"],
            width=300,
        )
        self.preset.param.watch(lambda e: self._on_preset(e.new), "value")
        self.model = pn.widgets.Select(
            name="material model",
            options=list(MODELS),
            value=self.explorer.model,
            css_classes=["dm-model"],
            width=300,
        )
        self.model.param.watch(lambda e: self._on_model(e.new), "value")
        self.units_w = pn.widgets.RadioButtonGroup(
            options=["SI", "normalised"], value="SI", css_classes=["dm-units"]
        )
        self.units_w.param.watch(lambda e: self._on_units(e.new), "value")
        self.f1 = TextPane("dm-f1", "font-size:20px;font-weight:bold", width=600, height=34)
        self.status = TextPane("dm-status", "font-family:monospace", width=900, height=60)
        self.warnings = TextPane("dm-warnings", "color:#a05a00", width=900, height=44)
        self.table = pn.pane.HTML("", width=430, height=300)
        self.mode_w = pn.widgets.IntInput(
            name="mode # to view (a row of the table; 0: none)",
            start=0,
            end=1000,
            value=0,
            css_classes=["dm-mode"],
            width=220,
        )
        self.mode_w.param.watch(lambda e: self._on_select_mode(e.new), "value")
        self.animate = pn.widgets.Toggle(
            name="animate the selected mode", value=False, css_classes=["dm-animate"], width=220
        )
        self.animate.param.watch(lambda e: self._on_animate(e.new), "value")
        self._model_label()
        self._build_downloads()

    def _build_downloads(self):
        """The export buttons: the case (.toml), the figures (.png), the data (.nc)."""
        items = [
            ("toml", "Export case (.toml)", self._toml),
            ("png", "Figures (.png)", self._png),
            ("nc", "Data (.nc)", self._nc),
        ]
        self._downloads = {
            ext: pn.widgets.FileDownload(
                callback=cb,
                filename=self._filename(ext),
                label=label,
                css_classes=[f"dm-export-{ext}"],
                width=200,
            )
            for ext, label, cb in items
        }

    def downloads(self):
        return list(self._downloads.values())

    def _filename(self, ext):
        return f"{self.explorer.name}-explore.{ext}"

    def _toml(self):
        import io

        return io.BytesIO(exports.case_toml(self.explorer))

    def _png(self):
        import io

        # disabled while infeasible; an empty file, never an error, if clicked meanwhile
        return io.BytesIO(exports.figures_png(self.shot) if self._feasible() else b"")

    def _nc(self):
        import io

        return io.BytesIO(exports.datasets_nc(self.shot) if self._feasible() else b"")

    def _feasible(self):
        return self.shot is not None and self.shot.ok

    # ---- events --------------------------------------------------------------------
    def _on_control(self, key, value):
        if self._quiet:
            return
        self._last_key = key
        if value is None or (isinstance(value, float) and not math.isfinite(value)):
            self.errors[key].text = f"{BY_KEY[key].label} must be a finite number, got {value}"
            return  # the state is unchanged: the f1 shown is still its own
        si = from_shown(key, float(value), self.units, self.scales)
        self.explorer.set(key, si)
        self.refresh()

    def _on_preset(self, name):
        if self._quiet:
            return
        spec = self.spec if name == self._spec_name else name
        self.explorer = Explorer.from_case(spec)
        self._last_key = None
        self._quiet = True
        try:
            self.model.value = self.explorer.model
        finally:
            self._quiet = False
        self._sync_controls()
        self.refresh()

    def _on_model(self, model):
        if self._quiet:
            return
        self.explorer.set_model(model)
        self._last_key = "model_parameter"
        self._sync_controls()
        self.refresh()

    def _on_units(self, label):
        self.units = Units(label == "normalised")
        self._sync_controls()
        self.refresh()

    def _on_select_mode(self, number):
        self._mode = None if not number else int(number) - 1
        self._draw_surface(0.0)

    def _on_animate(self, on):
        if on and getattr(self, "_anim", None) is None:
            self._anim = pn.state.add_periodic_callback(self._frame, period=FRAME_MS)
        elif not on and getattr(self, "_anim", None) is not None:
            self._anim.stop()
            self._anim = None
            self._draw_surface(0.0)

    def _frame(self):
        phase = math.sin(2 * math.pi * (time.perf_counter() - self._t0) / CYCLE_S)
        self._draw_surface(phase)

    # ---- updates -------------------------------------------------------------------
    def _sync_controls(self):
        """Show the explorer's values in the controls (their units as the switch says)."""
        self._quiet = True
        try:
            for c in CONTROLS:
                label, value = shown_control(
                    c, self.explorer.values.get(c.key), self.units, self.scales
                )
                w = self.controls[c.key]
                w.name = label
                w.value = 0.0 if value is None else float(value)
                if c.key in LOADS:
                    w.end = max(w.end, w.value) if not self.units.normalised else max(1.0, w.value)
                    w.step = c.step if not self.units.normalised else 0.001
            self._model_label()
        finally:
            self._quiet = False

    def _model_label(self):
        w = self.controls["model_parameter"]
        has = self.explorer.model in MODEL_PARAMS
        w.disabled = not has
        w.name = MODEL_LABELS.get(self.explorer.model, "model parameter (none for this model)")

    def refresh(self):
        """Ask for the snapshot of the controls (the fast path of every change): the
        background jobs stop, the worker solves (`explore.solver`), `_show` draws."""
        self.background.cancel_all()
        self._seq += 1
        seq = self._seq
        self.solver.submit(seq, self.explorer.name, self.explorer.entries())
        self._next_tick(lambda: self._still_solving(seq), PENDING_MS)

    def _still_solving(self, seq):
        """A solve slower than `PENDING_MS`: the last state's f1 and views go, so nothing
        on show belongs to other inputs than the controls'."""
        if seq != self._seq or self._shown == seq:
            return
        self.f1.text = "f1 = … (solving)"
        self.status.text = "solving…"
        self.warnings.text = ""
        self.figures.clear()
        self.table.object = ""
        self._downloads_enabled(False)

    def _downloads_enabled(self, on: bool) -> None:
        for ext in ("png", "nc"):
            self._downloads[ext].disabled = not on

    def _deliver(self, seq, shot):
        """A snapshot from the worker's reader thread: drawn on the document's next tick,
        under its lock."""
        self._next_tick(lambda: self._show(seq, shot))

    def _show(self, seq, shot):
        """Show the snapshot of request `seq`, unless a newer request has been made."""
        if seq != self._seq:
            return
        self._shown = seq
        if shot is None:  # the worker was stopped: the solve ran past its limit
            shot = Snapshot(
                error=f"refused: the solve took longer than {LIMIT_S:g} s and was "
                "stopped; change an input"
            )
        self.shot = shot
        self._downloads_enabled(shot.ok)
        # beside the control it names, else beside the one just changed
        where = shot.error_control or self._last_key
        for key, pane in self.errors.items():
            pane.text = _short(shot.error) if (shot.error and where == key) else ""
        if not shot.ok:
            self.f1.text = "f1 = —"
            self.status.text = shot.error
            self.warnings.text = ""
            self.figures.clear()
            self.table.object = ""
            return
        rescaled = shot.case.scales != self.scales
        self.scales = shot.case.scales
        if rescaled and self.units.normalised:  # the loads shown normalised by new scales
            self._sync_controls()
        self.f1.text = _f1_text(shot, self.units)
        self.status.text = f"ok ({shot.elapsed_ms:.0f} ms)"
        self.warnings.text = "\n".join(f"warning: {n}" for n in shot.flags + shot.warnings)
        # the figures and the table go in a message of their own, after f1's: the
        # browser shows the new f1 before it redraws them
        self._next_tick(lambda: self._show_views(seq, shot), VIEWS_DELAY_MS)

    def _next_tick(self, fn, delay_ms: int = 0):
        """Run `fn` on the document's loop after `delay_ms` (at once without a document)."""
        if self._doc is None:
            fn()
            return

        def run():
            with set_curdoc(self._doc):  # Panel's calls (periodic callbacks) need it
                fn()

        if delay_ms:  # from the loop's own thread only (not thread-safe)
            self._doc.add_timeout_callback(run, delay_ms)
        else:  # thread-safe: the worker's reader thread hands results over with it
            self._doc.add_next_tick_callback(run)

    def _show_views(self, seq, shot):
        if seq != self._seq:
            return
        self.figures.show(shot, self.units)
        self.table.object = spectrum_table(shot, self.units)
        self._draw_surface(0.0)
        self.background.inputs_changed(self.explorer.to_toml(), shot)

    def _draw_surface(self, phase):
        shot = self.shot
        if shot is None or not shot.ok:
            return
        if self._mode is None or self._mode >= len(shot.spectrum):
            self.figures.show_surface(surface.equilibrium_patches(shot.eq))
            self.figures.show_mode_section(None, self.units, shot.case.scales)
            return
        sp, i = shot.spectrum, self._mode
        f = self.units.omega(sp.omega[i], shot.case.scales)
        unit = "√(μ/ρ)/A" if self.units.normalised else "Hz"
        title = (
            f"3D view: mode n = {sp.harmonic[i]}, k = {sp.index[i]}, {sp.kind[i]}, "
            f"{f:.4f} {unit} (colour: normal displacement)"
        )
        self.figures.show_surface(surface.mode_patches(sp, i, phase), title)
        sec = surface.section(shot.eq, shot.spectrum, self._mode, phase)
        self.figures.show_mode_section(sec, self.units, shot.case.scales)

    def close(self):
        """End of the session: stop the animation and every background job."""
        if getattr(self, "_anim", None) is not None:
            self._anim.stop()
        self.solver.close()
        self.background.close()


def _short(message: str) -> str:
    """A message without its ``[normalised: …]`` restatement (the status line keeps it)."""
    head, sep, _ = message.partition(" [normalised: ")
    return head if sep else message


def _f1_text(shot, units: Units) -> str:
    if units.normalised:
        return f"f1 = ω1 {shot.omega1:.6f} √(μ/ρ)/A  ({shot.f1_hz:.4f} Hz)"
    return f"f1 = {shot.f1_hz:.4f} Hz"
