"""The carrier's public face (issue 20): the prescribed motion beside the model, the first
parameter named ``carrier`` (``system`` for a :class:`CarrierSystem`), errors naming the
Python parameter (the command line maps it to its flag), one default for the inverse's rtol."""

import inspect

import numpy as np
import pytest

from asymdyn import carrier as pkg
from asymdyn.carrier import equations, forward, inverse, job, motion, prescribed, programme
from asymdyn.defaults import INVERSE_RTOL
from asymdyn.errors import InputError

TABLE = "examples/vibrating_table/table.toml"
MOTION = "examples/vibrating_table/motion.toml"


def test_motion_lives_beside_the_model_and_is_exported():
    assert pkg.Motion is motion.Motion and pkg.load_motion is motion.load_motion
    assert {"Motion", "load_motion"} <= set(pkg.__all__)
    m = pkg.load_motion(MOTION)
    assert m.kind == "table" and m.table("ship").shape[1] == 13
    q, qd, qdd = m.functions(angles="ship")
    assert np.asarray(q(0.05)).shape == (6,) and m.derivative_error("ship") > 0


def test_the_rtol_floor_stays_where_the_command_line_reads_it():
    from asymdyn.carrier.inverse import RTOL_FLOOR

    assert RTOL_FLOOR == 1e-12


@pytest.mark.parametrize(
    "func",
    [forward.simulate, inverse.programmed_rotation, job.carrier_job, equations.assemble, equations.initial_equations],
)
def test_functions_of_the_description_call_it_carrier(func):
    first = next(iter(inspect.signature(func).parameters))
    assert first == "carrier"


@pytest.mark.parametrize(
    "func",
    [
        equations.flywheel_frames,
        equations.external_screw,
        equations.mount_forces,
        equations.screw_equations,
        equations.generalized_form,
        equations.momentum_in_inertial,
        equations.static_equilibrium,
        forward.accelerations,
        forward.compiled_constants,
        forward.programmed_rhs,
        prescribed.PrescribedMotion,
    ],
)
def test_functions_of_the_assembled_system_call_it_system(func):
    first = next(iter(inspect.signature(func).parameters))
    assert first == "system"


def test_programme_takes_the_carrier():
    assert next(iter(inspect.signature(programme.Programme).parameters)) == "carrier"


def test_the_inverse_rtol_default_is_the_one_constant():
    assert INVERSE_RTOL == 1e-8
    assert inspect.signature(inverse.programmed_rotation).parameters["rtol"].default == INVERSE_RTOL
    assert inspect.signature(job.carrier_job).parameters["rtol"].default == INVERSE_RTOL
    assert inverse.InverseSolution.__dataclass_fields__["rtol"].default == INVERSE_RTOL


def test_keyword_callers():
    c = pkg.load_carrier(TABLE)
    run = pkg.simulate(carrier=c, duration=0.01, dt=1e-3)
    assert run.dataset.sizes["time"] == 11
    assert pkg.initial_equations(carrier=c).to_dict()["K1"]
    assert equations.static_equilibrium(system=pkg.assemble(carrier=c)).shape == (6,)


@pytest.mark.parametrize(
    "kwargs, field, words",
    [
        ({"duration": -1.0}, "duration", "must be > 0 s"),
        ({"duration": 0.1, "dt": 0.0}, "dt", "must be > 0 s"),
        ({"duration": float("inf")}, "duration", "must be finite"),
        ({"duration": 1e9, "dt": 1e-6}, "duration", "output steps"),
    ],
)
def test_simulate_errors_name_the_parameter(kwargs, field, words):
    with pytest.raises(InputError) as exc:
        pkg.simulate(pkg.load_carrier(TABLE), **kwargs)
    assert exc.value.field == field and words in exc.value.message, str(exc.value)


@pytest.mark.parametrize(
    "kwargs, field, words",
    [
        ({"rtol": 2.0}, "rtol", "expected a tolerance from 1e-12 to 1, got 2.0"),
        ({"rtol": 1e-14}, "rtol", "expected a tolerance from 1e-12 to 1"),
        ({"initial_rates": [1.0, 2.0]}, "initial_rates", "expected 6 finite rates (one per flywheel)"),
    ],
)
def test_inverse_errors_name_the_parameter(kwargs, field, words):
    with pytest.raises(InputError) as exc:
        pkg.programmed_rotation(pkg.load_carrier(TABLE), pkg.load_motion(MOTION), verify=False, **kwargs)
    assert exc.value.field == field and words in exc.value.message, str(exc.value)
    assert not str(exc.value).startswith("--")
