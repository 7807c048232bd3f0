"""The public Python API named in the README and issue 3."""

import numpy as np

import asymdyn


def test_load_simulate_and_read_the_result(tmp_path):
    path = asymdyn.write_vehicle(asymdyn.preset("paper-9dof-asymmetric"), tmp_path / "v.toml")
    v = asymdyn.load_vehicle(path)
    sc = asymdyn.load_scenario("examples/vehicles/random-track.toml").model_copy(update={"duration": 1.0})
    r = asymdyn.simulate(v, sc)
    assert r.wheel_loads.dims == ("time", "wheel") and r.dataset.sizes["time"] == 501
    Q0 = r.dataset.static_wheel_load.values
    np.testing.assert_allclose(Q0, [asymdyn.static_state(v).wheel_load(w) for w in r.dataset.wheel.values], rtol=1e-12)
    assert r.assessment.max_unloading_ratio == max(w.max_unloading_ratio for w in r.assessment.wheels)


def test_carrier_api_is_named_like_the_vehicle_api():
    """Description -> assembled system -> result, through asymdyn.carrier's public names only;
    a free body falls as z = -g t^2 / 2 in standard gravity (the vehicle job's g)."""
    from asymdyn import carrier

    assert set(carrier.__all__) >= {"Carrier", "CarrierSystem", "assemble", "simulate", "programmed_rotation"}
    assert all(hasattr(carrier, name) for name in carrier.__all__)
    c = asymdyn.carrier_from_dict({"carrier": {"mass": 50.0, "inertia": [[2, 0, 0], [0, 3, 0], [0, 0, 4]]}})
    assert isinstance(carrier.assemble(c), asymdyn.CarrierSystem)
    run = carrier.simulate(c, duration=0.5, dt=0.01)
    t = run.dataset.time.values
    np.testing.assert_allclose(run.dataset.position.values[:, 2], -9.80665 * t**2 / 2, rtol=1e-9, atol=1e-12)
    doc = run.to_dict()
    assert abs(doc["final"]["V"][2] + 9.80665 * 0.5) < 1e-9  # V in E1: the body does not rotate
    np.testing.assert_allclose(carrier.initial_equations(c).acceleration, [0, 0, -9.80665, 0, 0, 0], atol=1e-12)


def test_the_vehicle_api_names_every_stage_and_loads_on_first_use():
    """asymdyn.vehicle's __all__ resolves, name by name, to the object its stage defines;
    importing one stage does not load the search or the job (names load on first use)."""
    import importlib
    import subprocess
    import sys

    from asymdyn import vehicle

    for name in vehicle.__all__:
        module = importlib.import_module(vehicle.SOURCES[name])
        assert getattr(vehicle, name) is getattr(module, name)
    code = "import sys, asymdyn.vehicle.model; print(any(m.startswith('asymdyn.vehicle.search') for m in sys.modules))"
    assert (
        subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.strip()
        == "False"
    )
