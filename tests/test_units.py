import pytest

from asymdyn import units


@pytest.mark.parametrize(
    "text, kind, si",
    [
        ("28.5 t", units.MASS, 28500.0),
        ("1.22 MN/m", units.STIFFNESS, 1.22e6),
        ("20 kN s/m", units.DAMPING, 2.0e4),
        ("20 kN*s/m", units.DAMPING, 2.0e4),
        ("120 km/h", units.SPEED, 120 / 3.6),
        ("61 t m^2", units.INERTIA, 61000.0),
        ("350 mm", units.LENGTH, 0.35),
        (2900, units.MASS, 2900.0),
    ],
)
def test_quantities_convert_to_si(text, kind, si):
    assert units.to_si(text, kind) == pytest.approx(si, rel=1e-14)


@pytest.mark.parametrize("text", ["1.2 kg", "3", "not a unit", "5 m/s"])
def test_wrong_or_missing_unit_is_refused(text):
    with pytest.raises(ValueError, match="stiffness"):
        units.to_si(text, units.STIFFNESS)
