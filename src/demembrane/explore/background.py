"""The explorer's background views: margins, critical curve, sweep, chart and p–v path.

Each view is a `jobs.Slot` of this page: a real ``demembrane`` command in a child process
(`explore.jobs`), cancelled as soon as any input changes, so no computation is left
running for stale inputs.  The margins (critical pressure at the case's voltage and
critical voltage at its pressure) and the critical curve (Fig. 5) start on their own
`DEBOUNCE_MS` after the inputs settle; the sweep, the stability chart and the path start
from their buttons.  A periodic callback polls the jobs (`POLL_MS`) and shows their
progress, their one-line errors and their figures; the curve is kept per membrane (it
does not depend on the loads), so moving a load only moves the operating point.
"""

from __future__ import annotations

import threading

import panel as pn
import tomllib

from . import jobs
from .text import TextPane

#: Quiet time after the last change before the margins and the curve start, ms.
DEBOUNCE_MS = 400
#: How often the page looks at its jobs, ms.
POLL_MS = 250
#: The views started by a button: label and job options.
HEAVY = {
    "sweep": "frequency sweep (25 points around f1/2 and f1)",
    "chart": "stability chart (principal tongues, 2 modes)",
    "path": "p–v path (pressure, to the critical point)",
}


def _membrane_key(case_toml: str) -> str:
    """The case without its loads: what the critical curve depends on."""
    data = tomllib.loads(case_toml)
    data.pop("loads", None)
    data.pop("uncertainty", None)
    return repr(sorted((k, sorted(v.items())) for k, v in data.items() if isinstance(v, dict)))


class Background:
    """The background views of one `Page`."""

    def __init__(self, page):
        self.page = page
        self.slots = {name: jobs.Slot() for name in ("margins", "curve", *HEAVY)}
        self.margin_text = TextPane("dm-margins", "font-family:monospace", width=430, height=60)
        self.curves: dict = {}  # membrane key → (volts, pascals)
        self._toml, self._shot, self._generation = None, None, 0
        self.progress, self.results, self.messages, self.buttons = {}, {}, {}, {}
        for view, label in HEAVY.items():
            self.buttons[view] = pn.widgets.Button(
                name=f"Run {label}", css_classes=[f"dm-run-{view}"], width=330
            )
            self.buttons[view].on_click(lambda _e, v=view: self.run(v))
            self.progress[view] = pn.indicators.Progress(
                value=0, max=100, width=330, visible=False, css_classes=[f"dm-progress-{view}"]
            )
            self.messages[view] = TextPane(
                f"dm-message-{view}", "font-family:monospace", width=860, height=44
            )
            self.results[view] = pn.Column(css_classes=[f"dm-result-{view}"])
        self._poll = pn.state.add_periodic_callback(self.poll, period=POLL_MS)

    def panel(self):
        rows = [
            pn.Column(self.buttons[v], self.progress[v], self.messages[v], self.results[v])
            for v in HEAVY
        ]
        return pn.Column(pn.pane.Markdown("#### On request (background, with progress)"), *rows)

    # ---- inputs ----------------------------------------------------------------------
    def cancel_all(self) -> None:
        """Any input changed: every job of this page stops now (its results are stale)."""
        self._generation += 1
        self._toml = self._shot = None  # until the new inputs' snapshot comes, feasible
        for slot in self.slots.values():  # a job done but not yet shown is stale too
            if slot.job is not None:
                slot.job._shown = True
        running = [slot for slot in self.slots.values() if _running(slot)]
        if running:  # reaped in a thread: the new f1 does not wait for the processes to end
            threading.Thread(target=jobs.cancel_all, args=(running,), daemon=True).start()
        for view in HEAVY:
            if self.progress[view].visible:
                self.messages[view].text = "cancelled: the inputs changed"
            self.progress[view].visible = False
            if self.results[view].objects:
                self.results[view].objects = []
        self.margin_text.text = ""
        self.page.figures.show_margins(None, None)

    def inputs_changed(self, case_toml: str, shot) -> None:
        """New feasible inputs: start the margins and the curve once they settle."""
        self._toml, self._shot = case_toml, shot
        self.margin_text.text = "margins: computing in the background…"
        generation = self._generation
        if pn.state.curdoc is None:
            return
        pn.state.add_periodic_callback(
            lambda: self._start_auto(generation), period=DEBOUNCE_MS, count=1
        )

    def _start_auto(self, generation: int) -> None:
        if generation != self._generation or self._toml is None:
            return  # the inputs changed again: a newer call will start them
        self.slots["margins"].start("margins", self._toml, name=self.page.explorer.name)
        key = _membrane_key(self._toml)
        if key in self.curves:
            self._show_curve(key)

    def _start_curve(self) -> None:
        """After the margins (one job at a time: the page's own solves keep the cores),
        the critical curve of this membrane unless it is known already."""
        if self._toml is None or _membrane_key(self._toml) in self.curves:
            return
        self.slots["curve"].start("curve", self._toml, {"points": 24}, name=self.page.explorer.name)

    def run(self, view: str) -> None:
        """A button: start the heavy `view` for the current inputs."""
        if self._toml is None or self._shot is None or not self._shot.ok:
            self.messages[view].text = "not started: the inputs are infeasible (or still solving)"
            return
        options = {} if view == "path" else {"f1_hz": self._shot.f1_hz}
        self.slots[view].start(view, self._toml, options, name=self.page.explorer.name)
        self.progress[view].value, self.progress[view].visible = -1, True
        self.messages[view].text = f"running {view}…"
        self.results[view].objects = []

    # ---- polling ---------------------------------------------------------------------
    def poll(self) -> None:
        self._poll_margins()
        self._poll_curve()
        for view in HEAVY:
            self._poll_heavy(view)

    def _poll_margins(self) -> None:
        job = self.slots["margins"].job
        if job is None or getattr(job, "_shown", False) or job.state == "running":
            return
        job._shown = True
        if job.state in ("done", "failed") and self._shot is not None:
            self._start_curve()
        if job.state != "done" or self._shot is None:
            if job.state == "failed":
                self.margin_text.text = f"margins: {job.message}"
            return
        case = self._shot.case
        notes = caveats(job)
        pc, vc = job.result.get("critical_pressure"), job.result.get("critical_voltage")
        p_share = case.pressure / pc if pc else None
        v_share = case.voltage / vc if vc else None
        self.page.figures.show_margins(p_share, v_share)
        self.margin_text.text = (
            f"critical pressure {_value(pc, 'Pa')} at Φ = {case.voltage:g} V "
            f"(p at {_share(p_share)})\ncritical voltage {_value(vc, 'V')} at p = "
            f"{case.pressure:g} Pa (Φ at {_share(v_share)})"
        ) + "".join(f"\n{n}" for n in notes)

    def _poll_curve(self) -> None:
        job = self.slots["curve"].job
        if job is None or getattr(job, "_shown", False) or job.state == "running":
            return
        job._shown = True
        if job.state != "done" or self._toml is None:
            return
        curve = job.result["curve"]
        key = _membrane_key(self._toml)
        self.curves[key] = (_flat(curve["voltage_dc"]), _flat(curve["pressure"]))
        if len(self.curves) > 32:  # bounded: the oldest membranes go first
            self.curves.pop(next(iter(self.curves)))
        self._show_curve(key)

    def _show_curve(self, key: str) -> None:
        volts, pascals = self.curves[key]
        case = self._shot.case
        self.page.figures.show_curve(
            volts,
            pascals,
            (case.voltage, case.pressure),
            ("DC voltage Φ (V)", "critical pressure p (Pa)"),
        )

    def _poll_heavy(self, view: str) -> None:
        job = self.slots[view].job
        if job is None or getattr(job, "_shown", False):
            return
        bar = self.progress[view]
        if job.state == "running":
            p = job.progress
            bar.value = -1 if p is None else int(round(100 * p))
            self.messages[view].text = job.message
            return
        job._shown = True
        bar.visible = False
        # a partly failed run is not shown as a plain success: the command's warnings and
        # the flags and notes of its record go with the message
        self.messages[view].text = "\n".join([job.message, *caveats(job)])
        if job.state == "done" and "png" in job.files:
            with open(job.files["png"], "rb") as fh:
                image = pn.pane.PNG(fh.read(), width=860)
            items = [image]
            if "nc" in job.files:
                with open(job.files["nc"], "rb") as fh:
                    data = fh.read()
                items.append(
                    pn.widgets.FileDownload(
                        file=_bytes_file(data),
                        filename=f"{self.page.explorer.name}-{view}.nc",
                        label=f"{view} data (.nc)",
                        css_classes=[f"dm-export-{view}"],
                        width=200,
                    )
                )
            self.results[view].objects = items

    def close(self) -> None:
        """The session ended: stop polling and close every job (their folders go)."""
        self._poll.stop()
        jobs.cancel_all(self.slots.values(), close=True)


def caveats(job) -> list[str]:
    """The command's ``warning:`` lines and the ``flags`` and ``notes`` of its JSON
    record(s) (the margins job holds two, under "pressure" and "voltage")."""
    out = list(job.warnings)
    result = job.result if isinstance(job.result, dict) else {}
    records = [result] + [r for r in result.values() if isinstance(r, dict) and "schema" in r]
    for record in records:
        for key in ("flags", "notes"):
            out += [f"{key[:-1]}: {x}" for x in record.get(key) or [] if isinstance(x, str)]
    return list(dict.fromkeys(out))


def _value(x, unit: str) -> str:
    return "none found" if x is None else f"{x:.4g} {unit}"


def _share(x) -> str:
    return "—" if x is None else f"{100 * x:.0f} %"


def _running(slot) -> bool:
    job = slot.job
    return job is not None and job.state == "running"


def _flat(values) -> list:
    """A curve's column (one curve: a list, or a list of one list)."""
    if values and isinstance(values[0], list):
        values = values[0]
    return [float("nan") if v is None else float(v) for v in values]


def _bytes_file(data: bytes):
    import io

    return io.BytesIO(data)
