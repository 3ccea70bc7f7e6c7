"""ejtune.Controller, the deployable controller (SPEC §10 "The controller on the robot"), against
values worked out by hand from docs/digital_controller.md (the same derivations as
tests/controller_step_test.cpp), and its bad input."""
import math
import re

import numpy as np
import pytest

from conftest import DATA, SOURCE

ARM = SOURCE / "tests" / "data" / "deploy-2r.yaml"
GAINS = SOURCE / "tests" / "data" / "deploy-2r-gains.yaml"


def test_updates_follow_the_law_by_hand(ejtune):
    # K_P = 6, β = 0.5 ⇒ K_P' = 12, K_D = 0.5, q_d = 1, 10 Hz, timer T = 0.2 s (samples 2 and 4):
    #   k  θ̃     q̃     v    update                                   c_k
    #   0  0     0     0    u = 0, θ_d = 1                           12
    #   1  0.5   0.4   5                                             12·0.5 − 2.5 = 3.5
    #   2  0.8   0.7   3    u = 12·0.2 = 2.4, θ_d = 0.8 + 0.3 = 1.1  12·0.3 − 1.5 + 2.4 = 4.5
    #   3  1.0   0.9   2                                             12·0.1 − 1 + 2.4 = 2.6
    #   4  1.05  0.95  0.5  u = 2.4 + 12·0.05 = 3, θ_d = 1.1         12·0.05 − 0.25 + 3 = 3.35
    c = ejtune.Controller([1.0], kp=6, kd=0.5, beta=0.5, trigger="timer", period=0.2, control_rate=10)
    theta = [0.0, 0.5, 0.8, 1.0, 1.05]
    q = [0.0, 0.4, 0.7, 0.9, 0.95]
    command = [12.0, 3.5, 4.5, 2.6, 3.35]
    velocity = [0.0, 5.0, 3.0, 2.0, 0.5]
    u = [0.0, 0.0, 2.4, 2.4, 3.0]
    theta_d = [1.0, 1.0, 1.1, 1.1, 1.1]
    updated = [False, False, True, False, True]
    for k in range(5):
        out = c.step(k / 10, [theta[k]], [q[k]])
        assert isinstance(out, np.ndarray) and out.shape == (1,)
        assert out[0] == pytest.approx(command[k], abs=1e-11), k
        assert c.updated == updated[k], k
        assert c.velocity[0] == pytest.approx(velocity[k], abs=1e-12), k
        assert c.feed_forward[0] == pytest.approx(u[k], abs=1e-12), k
        assert c.motor_reference[0] == pytest.approx(theta_d[k], abs=1e-12), k
        assert c.demanded[0] == out[0]  # no limit
    # reset(): sample 0 again, θ̃ = 0.2 ⇒ c = 12(1 − 0.2) = 9.6 with u = 0, θ_d = q_d
    c.reset()
    assert c.step(0.0, np.array([0.2]), np.array([0.1]))[0] == pytest.approx(9.6, abs=1e-12)
    assert c.feed_forward[0] == 0.0 and c.motor_reference[0] == 1.0 and not c.updated


def test_saturation_keeps_the_demand(ejtune):
    # K_P' = (30, 8)/0.5 = (60, 16); q_d = (0.4, −0.2), θ̃_0 = (0.1, 0.3) ⇒ demanded
    # (60·0.3, 16·(−0.5)) = (18, −8), commanded within L = (5, 2): (5, −2).
    c = ejtune.Controller([0.4, -0.2], kp=[30, 8], kd=[0.1, 0.02], beta=0.5, controller={"rate": 100},
                          torque_limit=[5, 2])
    out = c.step(0.0, [0.1, 0.3], [0.0, 0.0])
    assert list(out) == [5.0, -2.0]
    assert c.demanded == pytest.approx([18.0, -8.0], abs=1e-12)
    # Sample 1 (Δt = 0.01): θ̃ = (0.35, −0.15) ⇒ v = (25, −45),
    # c = (60·0.05 − 0.1·25, 16·(−0.05) + 0.02·45) = (0.5, 0.1), inside the limit.
    out = c.step(0.01, [0.35, -0.15], [0.0, 0.0])
    assert out == pytest.approx([0.5, 0.1], abs=1e-11)
    assert c.velocity == pytest.approx([25.0, -45.0], abs=1e-9)
    assert list(c.torque_limit) == [5.0, 2.0]


def test_velocity_filter_from_the_controller_block(ejtune):
    # f_c = rate·ln 2/(2π) ⇒ a = 1 − exp(−2π f_c/rate) = 1/2; θ̃ = 0, 0.03, 0.05, 0.02 at 100 Hz:
    # v = 0, 3, 2, −3 and w = 0, 3/2, 7/4, 7/4 + (−3 − 7/4)/2 = −5/8.
    rate = 100.0
    c = ejtune.Controller([0.1], kp=2, kd=0.2, beta=0.5, period=10,
                          controller={"rate": rate, "delay": 1, "velocity_filter": rate * math.log(2) / (2 * math.pi)})
    for k, (theta, w) in enumerate(zip([0.0, 0.03, 0.05, 0.02], [0.0, 1.5, 1.75, -0.625])):
        c.step(k / rate, [theta], [0.0])
        assert c.velocity[0] == pytest.approx(w, abs=1e-12), k
    # c_3 = 4(0.1 − 0.02) − 0.2(−5/8) = 0.445
    assert c.demanded[0] == pytest.approx(0.445, abs=1e-12)


def test_arm_gives_the_block_and_the_limit(ejtune):
    # tests/data/deploy-2r.yaml: 1000 Hz, torque limit (100, 40); its gains: K_P' = (400, 250)/0.5
    # = (800, 500), a 0.5-s ramp, either trigger with min_dwell 0.5 s. θ̃ = q̃ = 0 held:
    # t = 0: τ = 0 ⇒ c = 0; t = 0.25: τ = 1/2, s = 1/2 ⇒ demanded (800·0.5·0.5, 500·0.5·(−0.3)) =
    # (200, −75), commanded (100, −40); no update before the dwell.
    arm = ejtune.load_arm(str(ARM))
    c = ejtune.Controller([0.5, -0.3], arm, gains=str(GAINS))
    assert c.rate == 1000.0 and c.dof == 2
    assert list(c.torque_limit) == [100.0, 40.0]
    assert c.current_ramp == 0.0  # not started
    zero = np.zeros(2)
    assert list(c.step(0.0, zero, zero)) == [0.0, 0.0]
    assert c.current_ramp == 0.5
    assert list(c.step(0.25, zero, zero)) == [100.0, -40.0]
    assert c.demanded == pytest.approx([200.0, -75.0], abs=1e-12)
    assert not c.updated
    # the arm's block overridden, its limit dropped
    d = ejtune.Controller("0.5, -0.3", arm, gains=str(GAINS), control_rate=500, no_limits=True)
    assert d.rate == 500.0 and d.torque_limit.size == 0
    assert "500 Hz" in repr(d)


def test_bad_input_raises_input_error(ejtune):
    gains = dict(kp=6, kd=0.5, beta=0.5)
    for kwargs, field in (
        (dict(control_rate=0), "control_rate"),
        (dict(control_rate=-5), "control_rate"),
        (dict(controller={"rate": 0}), "controller.rate"),
        (dict(controller={"rate": -1000, "delay": 1}), "controller.rate"),
        (dict(controller={"delay": 1}), "controller.rate"),
        (dict(controller={"rate": 1000, "bogus": 1}), "controller.bogus"),
        (dict(controller=1000), "controller"),
        (dict(control_rate=1000, delay=-1), "delay"),
        (dict(control_rate=1000, velocity_filter=-3), "velocity_filter"),
        (dict(control_rate=2e6), "control_rate"),
        (dict(control_rate=1000, torque_limit=[0]), "torque_limit"),
        (dict(control_rate=1000, no_such_keyword=1), "no_such_keyword"),
        (dict(), "control_rate"),  # no rate at all: the controller samples
    ):
        with pytest.raises(ejtune.InputError) as caught:
            ejtune.Controller([1.0], **gains, **kwargs)
        assert caught.value.field == field, (kwargs, str(caught.value))
        assert isinstance(caught.value, ValueError)
    with pytest.raises(ejtune.InputError) as caught:
        ejtune.Controller([1.0], kd=0.5, beta=0.5, control_rate=1000)
    assert caught.value.field == "kp"
    with pytest.raises(ejtune.InputError) as caught:  # an arm without a controller: block
        ejtune.Controller([1.0], ejtune.load_arm(str(DATA / "one-link.yaml")), **gains)
    assert caught.value.field == "control_rate" and "no controller: block" in str(caught.value)
    with pytest.raises(ejtune.InputError) as caught:  # q_desired of the wrong length for the arm
        ejtune.Controller([1.0, 2.0, 3.0], ejtune.load_arm(str(ARM)), gains=str(GAINS))
    assert caught.value.field == "q_desired"
    c = ejtune.Controller([1.0, 0.0], **gains, control_rate=1000)
    with pytest.raises(ejtune.InputError) as caught:
        c.step(0.0, [0.0], [0.0, 0.0])
    assert caught.value.field == "theta"
    with pytest.raises(ejtune.InputError) as caught:
        c.step(0.0, [0.0, 0.0], [0.0, math.nan])
    assert caught.value.field == "q"


def test_readme_deploy_block_is_the_example():
    # README "Deploying the gains" shows the example's core loop: the same lines as the file.
    readme = (SOURCE / "README.md").read_text()
    section = readme.split("## Deploying the gains", 1)[1].split("\n## ", 1)[0]
    block = re.search(r"```cpp\n(.*?)```", section, re.S).group(1)
    example = (SOURCE / "examples" / "deploy_loop.cpp").read_text()
    lines = [line.strip() for line in block.splitlines() if line.strip()]
    source = [line.strip() for line in example.splitlines() if line.strip()]
    first = source.index(lines[0])
    assert source[first:first + len(lines)] == lines
