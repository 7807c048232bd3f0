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
