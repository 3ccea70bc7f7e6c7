"""progress= (issue 23): the library prints nothing itself; a callable receives every line the
command line would print (α's, stage 1's and 2's, verify's) and stderr stays empty; True prints
them on stderr as the command line does."""


def test_alpha_progress_goes_to_the_callable_only(ejtune, seed_arm, capfd):
    lines = []
    # rtol 0 cannot be reached: the search runs 1.5 s and reports at 1 s.
    ejtune.alpha(seed_arm, method="certified", rtol=0, max_seconds=1.5, progress=lines.append)
    assert capfd.readouterr().err == ""
    assert lines and all(line.startswith("alpha: certified: ") for line in lines), lines


def test_alpha_progress_true_prints_on_stderr(ejtune, seed_arm, capfd):
    ejtune.alpha(seed_arm, method="certified", rtol=0, max_seconds=1.5, progress=True)
    err = capfd.readouterr().err.splitlines()
    assert err and all(line.startswith("alpha: certified: ") for line in err), err


def test_tune_progress_callable_gets_the_stages_lines(ejtune, seed_arm, capfd):
    lines = []
    t = ejtune.tune(seed_arm, mode="relaxed", evaluations=10, time_budget=3, holdout=0, max_horizon=40,
                    no_global=True, progress=lines.append)
    assert t.gains is not None
    assert capfd.readouterr().err == ""
    assert any(line.startswith("tune: stage 1 run ") for line in lines), lines
    assert any(line.startswith("tune: stage 2 ") for line in lines), lines
    assert any(line.startswith("verify: ") for line in lines), lines
