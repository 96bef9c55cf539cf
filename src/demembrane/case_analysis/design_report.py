"""The report of `demembrane design`: the design, its targets, its margins, and the
equilibrium and modes of the designed membrane, written as `analyze` writes its own
(`reports.write_report`, `reports.save_figure`).  ``summary.json`` and ``design.nc`` are
the run's `output.Result` (schema demembrane/1, `design_output`) — what ``--json``
prints — written by `output.write`."""

from __future__ import annotations

from pathlib import Path

from ..io import atomic_folder, check_out_dir
from ..output import write
from ..reports import (
    Bullets,
    Heading,
    Image,
    Paragraph,
    Table,
    new_figure,
    save_figure,
    write_report,
)
from .design_output import design_result
from .steps import equilibrium_step, modes_step

TITLE = "demembrane design"


def write_design_report(result, out_dir, record=None) -> Path:
    """Write the report of the `DesignResult` `result` into the folder `out_dir` (as a
    whole: an interrupted run leaves the previous folder as it was); returns it.
    `record`: its `output.Result` (default `design_output.design_result(result)`)."""
    from ..plotting import require_matplotlib

    require_matplotlib("design")
    check_out_dir(out_dir, "out_dir")
    record = design_result(result) if record is None else record
    with atomic_folder(out_dir, "out_dir") as tmp:
        _write(result, record, Path(tmp))
    return Path(out_dir)


def _write(result, record, out: Path) -> None:
    case = result.case
    fig, ax = new_figure((11, 0.45 * len(result.constraints) + 2.4), 1, 2)
    result.plot(ax=ax)
    save_figure(fig, out, "design")
    write(record, out / "design.nc")
    setup = case.to_setup()
    eq = equilibrium_step(case, setup, setup.membrane.build(), out)
    modes_step(case, eq, 6, out)
    write(record, out / "summary.json")
    write_report(out, report_blocks(result), TITLE)


def _unit(u: str) -> str:
    return u or "—"


def report_blocks(result) -> list:
    """The report of `result` as blocks (`demembrane.reports`)."""
    design = Table(
        ("variable", "low", "designed", "high", "unit"),
        tuple(
            (n, f"{a:.6g}", f"{v:.8g}", f"{b:.6g}", _unit(u))
            for n, a, v, b, u in zip(
                result.variables, result.low, result.values, result.high, result.units
            )
        ),
    )
    targets = Table(
        ("target", "requested", "achieved", "relative error"),
        tuple(
            (n, f"{r:.8g}", f"{a:.10g}", f"{a / r - 1:.2e}")
            for n, r, a in zip(result.targets, result.requested, result.achieved)
        ),
    )
    margins = Table(
        ("constraint", "margin (%)", "least (%)", "slack (%)", ""),
        tuple(
            (
                n,
                f"{100 * m:.4g}",
                f"{100 * q:.3g}",
                f"{100 * (m - q):.4g}",
                "binding" if n == result.binding else "",
            )
            for n, m, q in zip(result.constraints, result.margins, result.required)
        ),
    )
    q = result.quantities
    lines = [f"f1 = {q['f1']:.6g} Hz"] if "f1" in q else []
    lines += [f"{k} = {v:.6g} Hz" for k, v in q.items() if k.startswith("f") and k != "f1"]
    if "p_c" in q:
        lines.append(f"critical pressure at the peak voltage Φdc + Φac: {q['p_c']:.5g} Pa")
    if "phi_c" in q:
        lines.append(f"critical voltage at the design's pressure: {q['phi_c']:.5g} V")
    if "field" in q:
        lines.append(f"largest true field at the peak voltage: {q['field']:.4g} V/m")
    warning = [Paragraph(f"**warning: the optimum is not certified.** {n}") for n in result.notes]
    return [
        Heading(f"demembrane design of case `{result.case.name}`", 1),
        *warning,
        Paragraph(
            "The feasible design that meets the targets with the largest worst-case margin: "
            "SLSQP on the smallest slack (margin − least margin) with the targets as "
            f"equalities, from the best of a scrambled Sobol sample of the box. Gradients: "
            f"{result.gradients}. The prestretch changes on the case's ring (frame). "
            f"Worst slack {100 * result.worst:.4g}% ({result.binding} binds)."
        ),
        Heading("Design"),
        design,
        Heading("Targets"),
        targets,
        Heading("Margins"),
        margins,
        Bullets(tuple(lines)),
        Image("design.png", "margins and design"),
        Heading("The designed membrane"),
        Image("equilibrium.png", "equilibrium"),
        Image("modes.png", "modes"),
        Paragraph(
            "Data: `design.nc`, `equilibrium.nc`, `modes.nc`, `summary.json` (computed in "
            f"{result.stats.get('elapsed_s', 0.0):.1f} s, "
            f"{result.stats.get('evaluations', 0)} evaluations)."
        ),
    ]
