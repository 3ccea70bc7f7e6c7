"""Bad input raises ejtune.InputError (a ValueError) naming the file, line and field, or the keyword."""
import math

import pytest

from conftest import DATA


def test_input_error_is_a_value_error(ejtune):
    assert issubclass(ejtune.InputError, ValueError)


def test_bad_arm_file_names_file_line_and_field(ejtune):
    with pytest.raises(ValueError) as caught:
        ejtune.load_arm(str(DATA / "bad-mass.yaml"))
    e = caught.value
    assert isinstance(e, ejtune.InputError)
    text = str(e)
    assert "bad-mass.yaml" in text and "mass" in text
    assert e.line == 6  # the second link's line in the file
    assert ":6" in text
    assert "mass" in e.field


def test_missing_file(ejtune):
    with pytest.raises(ejtune.InputError) as caught:
        ejtune.load_arm(str(DATA / "no-such-arm.yaml"))
    assert "no-such-arm.yaml" in str(caught.value)


def test_bad_keyword_values_name_the_keyword(ejtune, seed_arm):
    good = dict(kp=600, kd=200, beta=0.47, q0=[0, 0, 0], qd=[0.1, 0, 0], duration=1.0)
    for key, value, words in (("kp", -1, "K_P must be positive"), ("beta", 0, "β must be positive"),
                              ("rtol", 0, "must be positive"), ("qd", [1, 2], "needs 3 values"),
                              ("period", 1e-6, "at least 0.001 s")):
        with pytest.raises(ejtune.InputError) as caught:
            ejtune.simulate(seed_arm, **{**good, key: value})
        assert caught.value.field == key and words in str(caught.value)
    with pytest.raises(ejtune.InputError) as caught:
        ejtune.simulate(seed_arm, **good, no_such_option=1)
    assert caught.value.field == "no_such_option"
    with pytest.raises(ejtune.InputError) as caught:
        ejtune.simulate(seed_arm, kd=200, beta=0.47, q0=[0, 0, 0], qd=[0, 0, 0])
    assert caught.value.field == "kp" and "required" in str(caught.value)


def test_check_with_the_seed_gains(ejtune, seed_arm):
    # SPEC §7 "high" with γ = 35: (a) λ_min(K) = 13500 > γα holds for the seed arm's α = 339.44
    # (the closed form of test_alpha.py: 35 · 339.44 = 11880), (b) λ_min(K_P) = 400 > α too.
    c = ejtune.check(seed_arm, kp=[600, 500, 400], kd=200, beta=0.47, gamma=35, no_global=True)
    d = c.to_dict()
    assert d["conditions"]["a"]["holds"] and d["conditions"]["b"]["holds"]
    assert c.alpha == pytest.approx(339.4365, abs=1e-3)
    assert d["conditions"]["a"]["rhs"] == pytest.approx(35 * c.alpha)
    assert d["conditions"]["a"]["lhs"] == pytest.approx(13500)


def test_options_problems_name_their_keyword(ejtune, seed_arm):
    gains = dict(kp=600, kd=200, beta=0.47)
    with pytest.raises(ejtune.InputError) as caught:
        ejtune.check(seed_arm, **gains, reduction=2, alpha=300)
    assert caught.value.field == "reduction" and "between 0 and 1" in str(caught.value)
    with pytest.raises(ejtune.InputError) as caught:
        ejtune.region(seed_arm, **gains, x="beta:0.1:1", y="beta:0.2:0.5", q0=[0, 0, 0], qd=[0, 0, 0])
    assert caught.value.field == "y" and "must differ" in str(caught.value)
    with pytest.raises(ejtune.InputError) as caught:
        ejtune.alpha(seed_arm, max_seconds=-1)
    assert caught.value.field == "max_seconds"


def test_one_parser_per_name(ejtune, seed_arm, tmp_path):
    """The drive model and the trigger are parsed by one function each (issue 23): region took any
    unknown model name as "reduced"; every call now refuses it alike."""
    run = dict(kp=[600, 500, 400], kd=[200, 200, 200], beta=0.47, q0="-pi/2,0,0", qd="pi/4,0,pi/2")
    with pytest.raises(ejtune.InputError, match="model"):
        ejtune.region(seed_arm, x="kp_scale:0.5:2", y="kd_scale:0.5:2", out=str(tmp_path / "r"), model="reduce", **run)
    with pytest.raises(ejtune.InputError, match="model"):
        ejtune.simulate(seed_arm, model="Complete", **run)
    with pytest.raises(ejtune.InputError, match="trigger"):
        ejtune.simulate(seed_arm, trigger="Timer", **run)
    assert not (tmp_path / "r").exists()
