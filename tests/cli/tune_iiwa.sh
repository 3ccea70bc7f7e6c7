#!/usr/bin/env bash
# ejtune tune on a 7-joint URDF arm (KUKA LBR iiwa 7, arms/iiwa7.yaml with the file's own K),
# strict and relaxed, random tuning scenarios and held-out ones (issue 7). Everything the tuner
# claims is checked from outside it:
#   - strict is feasible exactly when λ_min(K) > 2α (SPEC §4), with K read from the arm file and
#     α from `ejtune alpha`; a stiffness below 2α must exit 3 naming the violated condition;
#   - the conditions (a)–(d) of the strict gains, recomputed here from K, α and the gains file,
#     and as `ejtune check --gains` reports them;
#   - the gains file is accepted by `ejtune simulate --gains` and `ejtune verify --gains`, and
#     verify reproduces the tuner's verification;
#   - every claimed convergence (tuning and held-out scenarios) re-simulated with integrator
#     tolerances 100× tighter: converged, at about the claimed time, final ‖q − q_d‖∞ < tol;
#   - the tuned gains are no slower than the textbook loop (K_P' = K, K_D = 2√(K_P' B), β = 0.25,
#     T = 1 s, ramp 0.5 s) on the same scenarios: stage 2 scans that loop, so it can lose to it
#     only by what its band margin and integrator tolerance move (2 % here).
# The bench/reference SciPy simulator is planar-only, hence the tighter re-simulation.
# Stage 2's work budget is cut (--work-budget, a quarter) to keep the test short and its result the same on every machine. Everything here runs with
# --no-limits: this is the unconstrained tuner; tune_iiwa_limits.sh checks it within the arm's
# published limits, against the MuJoCo reference.
set -euo pipefail
ejtune="$1"; src="$2"
arm="$src/arms/iiwa7.yaml"
work="$(mktemp -d "${TMPDIR:-/tmp}/tune_iiwa.XXXXXX")"
trap 'rm -rf "$work"' EXIT
common=(--random 3 --seed 5 --holdout 2 --work-budget 3e7 --quiet --no-limits)

"$ejtune" alpha "$arm" --json > "$work/alpha.json" 2> /dev/null

# Below 2α no gains satisfy (a)–(d): exit 3, nothing written, the reason names (a)/(c).
set +e
"$ejtune" tune "$arm" --mode strict --stiffness 100,100,100,100,100,100,100 "${common[@]}" --json \
  --out "$work/soft" > "$work/soft.json" 2> "$work/soft.err"
rc=$?
set -e
[ "$rc" -eq 3 ] || { echo "FAIL: strict tune with K = 100 exited $rc, expected 3"; cat "$work/soft.err"; exit 1; }
[ ! -e "$work/soft/gains.yaml" ] || { echo "FAIL: an infeasible tune wrote gains"; exit 1; }

for mode in strict relaxed; do
  "$ejtune" tune "$arm" --mode $mode "${common[@]}" --json --out "$work/$mode" > "$work/$mode.json" 2> "$work/$mode.err" \
    || { echo "FAIL: $mode tune exited $?"; tail -5 "$work/$mode.err"; exit 1; }
  "$ejtune" verify "$arm" --gains "$work/$mode/gains.yaml" --scenarios "$work/$mode/scenarios.yaml" --json --no-limits \
    > "$work/$mode.verify.json" 2> /dev/null || { echo "FAIL: verify rejected the $mode gains"; exit 1; }
done

/usr/bin/python3 - "$ejtune" "$arm" "$work" <<'PY'
import json, math, re, subprocess, sys
import numpy as np
import yaml

ejtune, arm, work = sys.argv[1:4]
K = np.array(yaml.safe_load(open(arm))["joints"]["stiffness"], dtype=float)
B = np.array(yaml.safe_load(open(arm))["joints"]["rotor_inertia"], dtype=float)
alpha = json.load(open(f"{work}/alpha.json"))["alpha"]
assert alpha["certified"], alpha
vec = lambda v: ",".join(repr(float(x)) for x in v)

# Strict feasible iff λ_min(K) > 2α (K = 100 < 2α was refused above, with the reason).
soft = json.load(open(f"{work}/soft.json"))
assert soft["feasible"] is False and "gains" not in soft, soft
reason = soft["reason"]
assert "(a)" in reason and "(c)" in reason and "λ_min(K) = 100 " in reason, reason
two_alpha = float(re.search(r"≤ 2α = ([0-9.eE+-]+)", reason).group(1))
assert 2 * alpha["lower"] * (1 - 1e-6) <= two_alpha <= 2 * alpha["upper"] * (1 + 2e-3), (two_alpha, alpha)
assert 100.0 <= 2 * alpha["lower"], (alpha, "K = 100 should be below 2α")
assert K.min() > 2 * alpha["upper"], "the iiwa's own K should allow strict tuning"

def simulate(gains_file, s, duration, extra=()):
    out = subprocess.run([ejtune, "simulate", arm, "--gains", gains_file, f"--q0={vec(s['q0'])}",
                          f"--qd={vec(s['qd'])}", "--duration", repr(duration), "--json", "--no-limits", *extra],
                         check=True, capture_output=True, text=True).stdout
    return json.loads(out)

def hand_set(s, duration):
    # The textbook loop: motor PD as stiff as the joint (K_P/β = K), the rotor critically damped
    # on it (K_D = 2√(K_P' B)), β = 0.25, T = 1 s, a 0.5 s ramp.
    beta = 0.25
    kp, kd = beta * K, 2 * np.sqrt(K * B)
    out = subprocess.run([ejtune, "simulate", arm, "--kp", vec(kp), "--kd", vec(kd), "--beta", repr(beta),
                          "--period", "1", "--ramp", "0.5", f"--q0={vec(s['q0'])}", f"--qd={vec(s['qd'])}",
                          "--duration", repr(duration), "--json", "--no-limits"], check=True, capture_output=True, text=True).stdout
    return json.loads(out)

for mode in ("strict", "relaxed"):
    tune = json.load(open(f"{work}/{mode}.json"))
    g = tune["gains"]
    gains_file = f"{work}/{mode}/gains.yaml"
    kp, kd, beta, gamma = np.array(g["kp"]), np.array(g["kd"]), g["beta"], g["gamma"]
    assert tune["feasible"] and tune["mode"] == mode
    assert yaml.safe_load(open(gains_file))["kp"] == g["kp"]
    # (a)–(d) from K, α and the gains, with the tighter of the two certified upper bounds of α.
    a_up = min(alpha["upper"], tune["alpha"])
    assert tune["alpha_bracket"]["lower"] <= alpha["upper"] and alpha["lower"] <= tune["alpha"]
    holds = {"a": K.min() > gamma * a_up, "b": kp.min() > a_up, "c": gamma > 2,
             "d": 0 < beta < (gamma - 2) / (2 * gamma)}
    # `ejtune check` on the gains file, with that α.
    check = json.loads(subprocess.run([ejtune, "check", arm, "--gains", gains_file, "--alpha", repr(a_up), "--json"],
                                      check=True, capture_output=True, text=True).stdout)
    for c in "abcd":
        assert check["conditions"][c]["holds"] == holds[c], (mode, c, check["conditions"][c], holds)
    for c in "abcd":
        assert check["conditions"][c]["holds"] == tune["conditions"]["conditions"][c]["holds"], (mode, c)
    if mode == "strict":
        assert all(holds.values()), holds
        assert check["all_hold"] and tune["conditions"]["all_hold"]
    rho = (gamma * beta + 1) / (gamma - 1 - gamma * beta)
    if all(holds.values()):
        assert abs(check["rho_bound"] - rho) <= 1e-9 * rho, (check["rho_bound"], rho)

    # verify reproduces the tuner's verification of the tuning scenarios.
    verify = json.load(open(f"{work}/{mode}.verify.json"))
    tuned = [o for o in tune["verification"]["per_scenario"] if not o["held_out"]]
    # The 3 given pairs, then those the adversarial workspace rounds added (scenarios.yaml has all).
    assert verify["converged"] == verify["scenarios"] == len(tuned) == tune["tuning_scenarios"] >= 3, verify
    assert abs(verify["worst_time"] - tune["verification"]["tuning"]["worst_time"]) <= 1e-9

    # Every claimed convergence, re-simulated with 100× tighter integration.
    tol = tune["verification"]["tolerance"]
    window = max(2 * g["period"], 2.0)
    worst_tuned = worst_hand = 0.0
    for o in tune["verification"]["per_scenario"]:
        assert o["converged"], o
        t_c = o["convergence_time"]
        # A wall-clock budget far past the default: a sanitizer build runs the tight integration
        # several times slower, and the default budget cut it short there.
        run = simulate(gains_file, o, t_c + 2 * window + 1, ("--rtol", "1e-11", "--atol", "1e-11", "--max-seconds", "900"))
        assert run["converged"], (mode, o["origin"], run["final"])
        # t_c is where ‖q − q_d‖∞ last enters the band: tighter integration moves it by little,
        # unless a later excursion grazes the band (its peak within rounding of tol: one run sees
        # it cross, the other not). Then the same run with the band widened by 0.1 % must agree.
        if abs(run["convergence_time"] - t_c) > 0.02 + 0.01 * t_c:
            wide = simulate(gains_file, o, t_c + 2 * window + 1, ("--rtol", "1e-11", "--atol", "1e-11",
                            "--max-seconds", "900", "--tol", repr(1.001 * tol)))
            assert abs(wide["convergence_time"] - t_c) <= 0.02 + 0.01 * t_c, \
                (o["origin"], run["convergence_time"], wide["convergence_time"], t_c)
        final_inf = max(abs(a - b) for a, b in zip(run["final"]["q"], o["qd"]))
        assert final_inf < tol, final_inf
        peak = np.array(run["peak_demanded_torque"])
        assert np.allclose(peak, o["peak_demanded_torque"], rtol=1e-2), (peak, o["peak_demanded_torque"])
        if not o["held_out"]:
            worst_tuned = max(worst_tuned, run["convergence_time"])
            hand = hand_set(o, 40.0)
            worst_hand = max(worst_hand, hand["convergence_time"] if hand["converged"] else math.inf)
    peaks = np.max([o["peak_demanded_torque"] for o in tune["verification"]["per_scenario"]], axis=0)
    print(f"{mode}: worst tuning t_c {worst_tuned:.3f} s (hand-set {worst_hand:.3f} s), held-out "
          f"{tune['verification']['held_out']['converged']}/{tune['verification']['held_out']['scenarios']}, "
          f"conditions {'hold' if all(holds.values()) else 'do not hold'} {holds}, peak torque "
          f"{[round(float(x)) for x in peaks]} Nm, {tune['seconds']:.1f} s")
    assert worst_tuned <= 1.02 * worst_hand, (worst_tuned, worst_hand)
print("tune_iiwa: ok")
PY
