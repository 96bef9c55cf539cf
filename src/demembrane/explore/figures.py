"""The explorer's Bokeh figures and how a `Snapshot` fills them (no Panel here).

Each figure is made once per page and updated by replacing its `ColumnDataSource` data,
so a change of a control sends only numbers to the browser.  `Units` says how values are
shown: SI (mm, Hz, MV/m, Pa, V) or normalised (lengths by A, ω in √(μ/ρ)/A, fields in
√(μ/ε), P = pA/(μH), φ = Φ/(H√(μ/ε)); docs/model.md).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from bokeh.models import ColumnDataSource, LinearColorMapper, Span
from bokeh.palettes import Category10, Viridis256
from bokeh.plotting import figure

from ..present import quantity, si
from . import surface

#: The size of each figure, px.
WIDTH, HEIGHT = 430, 300
KIND_COLOURS = {
    "out-of-plane": Category10[10][0],
    "radial": Category10[10][1],
    "torsional": Category10[10][2],
    "mixed": Category10[10][3],
}


@dataclass(frozen=True)
class Units:
    """How the page shows values: `normalised` or SI."""

    normalised: bool = False

    def length(self, value, scales):
        return value if self.normalised else si(value, "A", scales, "mm")

    def length_unit(self) -> str:
        return "A" if self.normalised else "mm"

    def omega(self, value, scales):
        return value if self.normalised else quantity("omega", value, scales, "Hz")

    def omega_label(self) -> str:
        return "ω (√(μ/ρ)/A)" if self.normalised else "f (Hz)"

    def field(self, value, scales):
        return value if self.normalised else si(value, "sqrt(mu/epsilon)", scales) / 1e6

    def field_unit(self) -> str:
        return "√(μ/ε)" if self.normalised else "MV/m"


def _figure(title, x_label, y_label, **kw):
    fig = figure(
        title=title,
        width=WIDTH,
        height=HEIGHT,
        x_axis_label=x_label,
        y_axis_label=y_label,
        tools="pan,wheel_zoom,box_zoom,reset,save",
        toolbar_location="right",
        **kw,
    )
    return fig


class Figures:
    """The figures of one page and their sources."""

    def __init__(self):
        self.shape_src = ColumnDataSource({"x": [], "z": []})
        self.mode_src = ColumnDataSource({"x": [], "z": []})
        self.shape = _figure("inflated shape (meridian section)", "x", "z", match_aspect=True)
        self.shape.line("x", "z", source=self.shape_src, line_width=2, color="#444444")
        self.shape.line("x", "z", source=self.mode_src, line_width=2, color=Category10[10][3])
        self.surface_src = ColumnDataSource({"xs": [], "ys": [], "value": [], "depth": []})
        self.mapper = LinearColorMapper(palette=Viridis256)
        self.surface = _figure("3D view", "", "", match_aspect=True)
        self.surface.patches(
            "xs",
            "ys",
            source=self.surface_src,
            line_color="#22222233",
            line_width=0.3,
            fill_color={"field": "value", "transform": self.mapper},
        )
        self.surface.axis.visible = False
        self.surface.grid.visible = False
        self.stretch_src = ColumnDataSource({"R": [], "s1": [], "s2": []})
        self.stretch = _figure("stretches", "R/A (reference radius)", "stretch")
        self.stretch.line(
            "R", "s1", source=self.stretch_src, legend_label="λ1 meridional", line_width=2
        )
        self.stretch.line(
            "R",
            "s2",
            source=self.stretch_src,
            legend_label="λ2 hoop",
            line_width=2,
            color=Category10[10][1],
        )
        self.stretch.legend.location = "bottom_left"
        self.field_src = ColumnDataSource({"R": [], "E": []})
        self.field = _figure("true field E = λ1λ2Φ/H", "R/A (reference radius)", "E")
        self.field.line("R", "E", source=self.field_src, line_width=2)
        self.breakdown = Span(
            location=0,
            dimension="width",
            line_color="red",
            line_dash="dashed",
            line_width=2,
            visible=False,
        )
        self.field.add_layout(self.breakdown)
        self.ladder_src = ColumnDataSource({"n": [], "f": [], "colour": [], "kind": []})
        self.ladder = _figure("spectrum by harmonic n", "harmonic n (nodal diameters)", "f")
        self.ladder.scatter(
            "n", "f", source=self.ladder_src, color="colour", size=7, legend_field="kind"
        )
        self.ladder.add_layout(self.ladder.legend[0], "right")
        self.margin_src = ColumnDataSource(
            {"name": ["pressure", "voltage"], "share": [0, 0], "colour": ["#888888", "#888888"]}
        )
        self.margins = figure(
            title="load / critical load",
            width=WIDTH,
            height=160,
            y_range=["voltage", "pressure"],
            x_range=(0, 1.05),
            toolbar_location=None,
            x_axis_label="fraction of critical",
        )
        self.margins.hbar(
            y="name", right="share", height=0.6, source=self.margin_src, color="colour"
        )
        self.curve_src = ColumnDataSource({"v": [], "p": []})
        self.point_src = ColumnDataSource({"v": [], "p": []})
        self.curve = _figure("operating point on the critical curve (Fig. 5)", "Φ", "p")
        self.curve.line("v", "p", source=self.curve_src, line_width=2)
        self.curve.scatter(
            "v", "p", source=self.point_src, size=11, color="red", marker="x", line_width=3
        )

    def show(self, shot, units: Units) -> None:
        """Fill the fast views from a feasible `Snapshot`."""
        eq, sp, s = shot.eq, shot.spectrum, shot.case.scales
        sec = surface.section(eq)
        lu = units.length_unit()
        self.shape_src.data = {"x": units.length(sec["x"], s), "z": units.length(sec["z"], s)}
        self.shape.xaxis.axis_label = f"x ({lu})"
        self.shape.yaxis.axis_label = f"z ({lu})"
        self.stretch_src.data = {"R": eq.R, "s1": eq.stretch1, "s2": eq.stretch2}
        self.field_src.data = {"R": eq.R, "E": units.field(eq.true_field, s)}
        self.field.yaxis.axis_label = f"E ({units.field_unit()})"
        bd = shot.case.breakdown_normalised()
        self.breakdown.visible = bd is not None
        if bd is not None:
            self.breakdown.location = float(units.field(bd, s))
        f = units.omega(sp.omega, s)
        self.ladder_src.data = {
            "n": sp.harmonic.astype(float),
            "f": np.asarray(f, float),
            "colour": [KIND_COLOURS.get(k, "#000000") for k in sp.kind],
            "kind": list(sp.kind),
        }
        self.ladder.yaxis.axis_label = units.omega_label()

    def clear(self) -> None:
        """Empty every view (an infeasible input: no stale state is left on show)."""
        for src in (
            self.shape_src,
            self.mode_src,
            self.surface_src,
            self.stretch_src,
            self.field_src,
            self.ladder_src,
            self.curve_src,
            self.point_src,
        ):
            src.data = {k: [] for k in src.data}
        self.breakdown.visible = False
        self.show_margins(None, None)

    def show_surface(
        self,
        data: dict,
        title: str = "3D view: the inflated surface, coloured by the area stretch λ1λ2",
    ) -> None:
        self.surface.title.text = title
        values = np.asarray(data["value"], float)
        lo, hi = (float(values.min()), float(values.max())) if values.size else (0, 1)
        if hi - lo < 1e-12:
            lo, hi = lo - 1.0, hi + 1.0
        self.mapper.low, self.mapper.high = lo, hi
        self.surface_src.data = data

    def show_mode_section(self, data: dict | None, units: Units, scales) -> None:
        if data is None:
            self.mode_src.data = {"x": [], "z": []}
            return
        self.mode_src.data = {
            "x": units.length(data["x"], scales),
            "z": units.length(data["z"], scales),
        }

    def show_margins(self, pressure_share, voltage_share) -> None:
        shares = [pressure_share, voltage_share]
        colours = [_margin_colour(x) for x in shares]
        self.margin_src.data = {
            "name": ["pressure", "voltage"],
            "share": [0.0 if x is None else min(x, 1.05) for x in shares],
            "colour": colours,
        }

    def show_curve(self, volts, pascals, point, labels) -> None:
        self.curve_src.data = {"v": list(volts), "p": list(pascals)}
        self.point_src.data = {"v": [point[0]], "p": [point[1]]}
        self.curve.xaxis.axis_label, self.curve.yaxis.axis_label = labels


def _margin_colour(share) -> str:
    """Green below 70 % of the critical load, amber to 90 %, red beyond."""
    if share is None:
        return "#888888"
    return "#2ca02c" if share < 0.7 else ("#ff9900" if share < 0.9 else "#d62728")
