"""A sweep's settings and points: what travels to the workers and what the journal keeps."""

import json
import pickle

import numpy as np
import pytest

from demembrane import InputError
from demembrane.analyses.sweep import sweep
from demembrane.analyses.sweep_points import SweepPoint, SweepSettings, material_text, run_point
from demembrane.materials import Material, material_by_name
from demembrane.membrane import Damping, MembraneSpec, Viscoelastic
from demembrane.parallel import Journal

SPEC = MembraneSpec(3.0, material_by_name("gent:jm=97.2"), 0.1, "dynamics")


def test_settings_pickle_with_their_objects():
    s = SweepSettings(
        SPEC, 0.1, 0.1, 0.01, 20.0, damping=Damping(0.02, 2, "rayleigh"),
        viscoelastic=Viscoelastic(0.5, (0.5,), (2.0,)),
    )  # fmt: skip
    back = pickle.loads(pickle.dumps(s))
    assert back == s and isinstance(back.damping, Damping)
    assert isinstance(back.viscoelastic, Viscoelastic)
    # the record is JSON-ready, names the mesh and leaves out the memory bound
    rec = back.record()
    assert json.loads(json.dumps(rec, allow_nan=False)) == rec
    assert (rec["elements"], rec["order"], rec["quadrature"]) == (5, 4, 5)
    assert rec["damping"] == {"ratio": 0.02, "mode": 2, "kind": "rayleigh"}
    assert "memory_limit" not in rec and "steps_per_period" not in rec


@pytest.mark.parametrize("text", ["neo-hookean", "gent:jm=97.2", "arruda-boyce:stretch_limit=6.0"])
def test_material_text_reads_back(text):
    assert material_text(material_by_name(text)) == text
    assert material_by_name(material_text(material_by_name(text))) == material_by_name(text)


def test_a_formula_material_is_named_by_its_formula():
    m = Material.from_expression("c*(I1-3)/2", c=1.0)
    assert material_text(m) == "expression c*(I1-3)/2:c=1.0"


def test_a_point_record_round_trips_and_writes_no_nan():
    ok = SweepPoint(2.0, 0.01, 0.002, np.nan, "harmonic", None, ["a flag"])
    rec = ok.to_record()
    assert rec["dominant_omega"] is None  # NaN is not JSON
    back = SweepPoint.from_record(json.loads(json.dumps(rec)), 2.0)
    assert (back.amplitude, back.stretch_amplitude, back.flags) == (0.01, 0.002, ["a flag"])
    assert np.isnan(back.dominant_omega) and back.error is None
    bad = SweepPoint.failed(3.0, "torn")
    back = SweepPoint.from_record(bad.to_record(), 3.0)
    assert back.error == "torn" and back.response == "failed" and np.isnan(back.amplitude)
    assert SweepPoint.from_record(rec, 2.5) is None  # another Ω
    assert SweepPoint.from_record(rec | {"amplitude": -1.0}, 2.0) is None


def test_the_journal_refuses_what_json_cannot_hold(tmp_path):
    j = Journal(tmp_path / "j", {"a": 1.0})
    j.start()
    with pytest.raises(ValueError):
        j.append(0, {"amplitude": float("nan")})


def test_a_worker_builds_the_membrane_from_its_spec():
    s = SweepSettings(SPEC, 0.1, 0.1, 0.01, 7.0)
    p = run_point(pickle.loads(pickle.dumps(s)), 2.0)
    assert p.error is None and p.amplitude > 0 and p.omega == 2.0


def test_a_spec_and_its_membrane_sweep_alike():
    a = sweep(SPEC, 0.1, 0.1, 0.01, [1.0, 2.0], 7.0, workers=1, progress=False)
    b = sweep(SPEC.build(), 0.1, 0.1, 0.01, [1.0, 2.0], 7.0, workers=1, progress=False)
    np.testing.assert_array_equal(a.amplitude, b.amplitude)  # bitwise: the same membrane
    assert a.settings == b.settings


@pytest.mark.parametrize(
    "kw, name",
    [
        ({"damping": {"ratio": 0.02}}, "damping"),
        ({"viscoelastic": {"equilibrium_factor": 1.0}}, "viscoelastic"),
        ({"breakdown_field": -1.0}, "breakdown_field"),
        ({"resume": True}, "resume"),
    ],
)
def test_sweep_refuses_dicts_and_names_the_parameter(kw, name):
    with pytest.raises(InputError, match=name) as e:
        sweep(SPEC, 0.1, 0.1, 0.01, [1.0, 2.0], 7.0, workers=1, progress=False, **kw)
    assert e.value.parameter == name


def test_sweep_refuses_a_membrane_of_another_type():
    with pytest.raises(InputError, match="MembraneSpec"):
        sweep(3.0, 0.1, 0.1, 0.01, [1.0, 2.0], 7.0, workers=1, progress=False)
