"""Ctrl-C interrupts a long run: the work runs with the GIL released and stops at its next check."""
import os
import signal
import subprocess
import sys
import time

from conftest import SOURCE

PROGRAM = """
import math, sys, time
import ejtune
arm = ejtune.load_arm(sys.argv[1])
print("start", flush=True)
started = time.monotonic()
try:
    # hours of simulated time, every second integrated: minutes of work if not interrupted
    ejtune.simulate(arm, kp=[600, 500, 400], kd=200, beta=0.47, q0=[-math.pi / 2, 0, 0],
                    qd=[math.pi / 4, 0, math.pi / 2], duration=1e5, max_seconds=600, series=False,
                    fast_forward=False)
    print("finished")
except KeyboardInterrupt:
    print("interrupted after %.2f s" % (time.monotonic() - started), flush=True)
"""


def test_ctrl_c_interrupts_simulate():
    p = subprocess.Popen([sys.executable, "-c", PROGRAM, str(SOURCE / "arms" / "seed-3r.yaml")],
                         stdout=subprocess.PIPE, text=True, env=os.environ.copy())
    assert p.stdout.readline().strip() == "start"
    time.sleep(1.0)
    sent = time.monotonic()
    p.send_signal(signal.SIGINT)
    out, _ = p.communicate(timeout=30)
    waited = time.monotonic() - sent
    assert out.startswith("interrupted"), out
    assert waited < 5.0, waited


def test_other_threads_run_during_a_simulation(ejtune, seed_arm):
    # The GIL is released: a Python thread counts while simulate works.
    import threading
    ticks = []
    stop = threading.Event()

    def count():
        while not stop.is_set():
            ticks.append(1)
            time.sleep(0.001)

    t = threading.Thread(target=count)
    t.start()
    ejtune.simulate(seed_arm, kp=[600, 500, 400], kd=200, beta=0.47, q0=[0, 0, 0], qd=[0.5, 0, 0], duration=300, series=False,
                    fast_forward=False)
    stop.set()
    t.join()
    assert len(ticks) > 5


ALPHA_PROGRAM = """
import sys, time
import ejtune
arm = ejtune.load_arm(sys.argv[1])
print("start", flush=True)
started = time.monotonic()
try:
    # the iiwa's certified bracket to a gap of 1e-12 with a minute's budget: the whole minute
    ejtune.alpha(arm, rtol=1e-12, max_seconds=60, max_boxes=1e12)
    print("finished after %.2f s" % (time.monotonic() - started))
except KeyboardInterrupt:
    print("interrupted after %.2f s" % (time.monotonic() - started), flush=True)
"""


def test_ctrl_c_interrupts_alpha():
    p = subprocess.Popen([sys.executable, "-c", ALPHA_PROGRAM, str(SOURCE / "arms" / "iiwa7.yaml")],
                         stdout=subprocess.PIPE, text=True, env=os.environ.copy())
    assert p.stdout.readline().strip() == "start"
    time.sleep(2.0)
    sent = time.monotonic()
    p.send_signal(signal.SIGINT)
    out, _ = p.communicate(timeout=70)
    assert out.startswith("interrupted"), out
    assert time.monotonic() - sent < 5.0
