"""ejtune.identify and ejtune.plan_rest_poses (SPEC §8 identify, §10; issue 24): a log from the
independent generator (bench/reference/rest_poses.py) identified from its file and from arrays,
the numbers against the generator's truth, and bad input as InputError."""
import json
import math
import subprocess

import numpy as np
import pytest

from conftest import SOURCE


@pytest.fixture(scope="module")
def iiwa_log(tmp_path_factory):
    work = tmp_path_factory.mktemp("identify")
    subprocess.run(["/usr/bin/python3", str(SOURCE / "bench" / "reference" / "rest_poses.py"),
                    str(SOURCE / "arms" / "iiwa7.yaml"), "--random", "15", "--seed", "2", "--payload-mass", "2.0",
                    "--payload-at", "0.04,-0.02,0.1", "--offsets", "random:0.002", "--samples", "20",
                    "--encoder-noise", "1e-5", "--torque-noise", "0.05", "--out", str(work / "log.csv"),
                    "--truth", str(work / "truth.json")], check=True)
    return work / "log.csv", json.loads((work / "truth.json").read_text())


def test_identify_a_file_matches_the_truth(ejtune, iiwa_log):
    path, truth = iiwa_log
    arm = ejtune.load_arm(str(SOURCE / "arms" / "iiwa7.yaml"))
    r = ejtune.identify(arm, str(path))
    assert math.isnan(r.stiffness[0]) and r.undetermined == ["K1"]
    assert np.allclose(r.stiffness[1:], truth["stiffness"][1:], rtol=0.02)
    assert abs(r.payload_mass - 2.0) < 0.05
    assert np.linalg.norm(r.payload_at - truth["payload_at"]) < 0.01
    assert r.stiffness_interval.shape == (7, 2)
    assert r.to_dict()["stiffness"]["value"][0] is None


def test_arrays_give_the_same_result_as_the_file(ejtune, iiwa_log):
    path, _ = iiwa_log
    arm = ejtune.load_arm(str(SOURCE / "arms" / "iiwa7.yaml"))
    rows = np.genfromtxt(path, delimiter=",", names=True, dtype=None, encoding="utf-8")
    q = np.column_stack([rows[f"q{j}"] for j in range(1, 8)])
    theta = np.column_stack([rows[f"theta{j}"] for j in range(1, 8)])
    u = np.column_stack([rows[f"u{j}"] for j in range(1, 8)])
    a = ejtune.identify(arm, q=q, theta=theta, u=u, pose=list(rows["pose"]))
    b = ejtune.identify(arm, str(path))
    assert np.allclose(a.stiffness[1:], b.stiffness[1:], rtol=1e-12)
    assert a.payload_mass == pytest.approx(b.payload_mass, rel=1e-12)


def test_plan_rest_poses_within_the_limits(ejtune):
    arm = ejtune.load_arm(str(SOURCE / "arms" / "iiwa7.yaml"))
    plan = ejtune.plan_rest_poses(arm, 10, seed=3)
    assert plan.poses.shape == (10, 7)
    assert "K1" in plan.undeterminable
    assert np.all(np.abs(plan.poses[:, 1]) <= 2.0944 + 1e-9)  # joint 2's URDF limit, ±120°
    assert plan.poses_yaml().count("- {pose:") == 10


def test_bad_input_raises_input_error(ejtune, tmp_path):
    arm = ejtune.load_arm(str(SOURCE / "arms" / "planar-2r.yaml"))
    (tmp_path / "few.csv").write_text("q1,q2,theta1,theta2,u1,u2\n0,0,0,0,1,1\n1,1,1,1,0,0\n")
    with pytest.raises(ejtune.InputError, match="too few rest poses"):
        ejtune.identify(arm, str(tmp_path / "few.csv"))
    with pytest.raises(ejtune.InputError, match="theta"):
        ejtune.identify(arm, q=np.zeros((4, 2)))
    with pytest.raises(ejtune.InputError, match="payload"):
        ejtune.identify(arm, str(tmp_path / "few.csv"), payload="maybe")
    with pytest.raises(ejtune.InputError, match="poses"):
        ejtune.plan_rest_poses(arm, 2)
    with pytest.raises(ejtune.InputError, match="bogus"):
        ejtune.plan_rest_poses(arm, 5, bogus=1)
