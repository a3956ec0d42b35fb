import dataclasses
import math

import pytest

from pmc_core import PARAMETER_UNITS, ParameterError, PmcError, PMCParameters


def test_defaults_are_the_card_section_4_values():
    p = PMCParameters()
    expected = dict(
        p=0.040,
        q=0.040,
        G=30,
        r=0.300,
        l=0.450,
        J_screw=2.0e-4,
        m_arm=1.5,
        c_arm=0.150,
        I_arm=0.010,
        m_forearm=0.5,
        m_nut=0.2,
        m_pm=1.5,
        I_pm=2.0e-3,
        payload=0,
        b_motor=2.0e-4,
        g=9.81,
        tau_max=10.0,
        omega_max=628,
    )
    assert p.to_dict() == pytest.approx(expected, rel=0, abs=0)
    assert list(p.to_dict()) == list(expected)
    assert set(PARAMETER_UNITS) == set(expected)


def test_keyword_construction_and_round_trip():
    p = PMCParameters(p=0.05, G=50.0, payload=1.2)
    assert (p.p, p.G, p.payload) == (0.05, 50.0, 1.2)
    assert PMCParameters.from_dict(p.to_dict()) == p
    assert p.replace(G=20).G == 20.0 and p.replace(G=20).p == 0.05
    with pytest.raises(dataclasses.FrozenInstanceError):
        p.p = 1.0  # frozen


@pytest.mark.parametrize(
    "field,value,match",
    [
        ("r", 0.0, "r: must be > 0"),
        ("l", -1.0, "l: must be > 0"),
        ("payload", -0.1, "payload: must be >= 0"),
        ("G", math.nan, "G: must be finite"),
        ("m_pm", math.inf, "m_pm: must be finite"),
        ("q", "abc", "q: expected a number"),
        ("tau_max", True, "tau_max: expected a number"),
    ],
)
def test_invalid_values_name_the_field(field, value, match):
    with pytest.raises(ParameterError, match=match) as err:
        PMCParameters(**{field: value})
    assert err.value.field == field
    assert isinstance(err.value, ValueError) and isinstance(err.value, PmcError)


def test_unknown_name_is_rejected():
    with pytest.raises(ParameterError, match="pitch: unknown robot parameter"):
        PMCParameters.from_dict({"pitch": 0.1})


def test_describe_has_units():
    d = PMCParameters.describe()
    assert d["tau_max"] == {"value": 10.0, "unit": "N*m", "description": "peak motor torque"}


def test_numpy_scalars_are_numbers_but_numpy_bools_are_not():
    import numpy as np

    p = PMCParameters(G=np.int64(50), p=np.float32(0.05))
    assert type(p.G) is float and p.G == 50.0 and p.p == pytest.approx(0.05, rel=1e-7)
    with pytest.raises(ParameterError, match="G: expected a number, got bool"):
        PMCParameters(G=np.bool_(True))
