#!/usr/bin/env bash
# `cmake --install` into an empty temporary prefix, then, from that prefix only:
#   - tests/downstream/ (find_package(ejtune CONFIG REQUIRED)) configured, built and run: the seed
#     arm's α bracket around the closed form 339.4365 (tests/cli/alpha.sh), the bad arm's error
#     naming file, line and field, the urdfdom plug-in loaded from the prefix;
#   - the Python module imported from the prefix: alpha brackets the same α, simulate returns
#     numpy series, a bad arm raises a ValueError naming the field, the Ipopt and urdfdom
#     plug-ins come from the prefix.
# The build tree's plug-ins are hidden (renamed) while the prefix is used, so nothing can fall
# back on them.
# Usage: package.sh BUILD_DIR SOURCE_DIR CMAKE PYTHON
set -euo pipefail
BUILD="$1" SRC="$2" CMAKE="$3" PY="$4"
WORK="$(mktemp -d "${TMPDIR:-/tmp}/ejtune-package.XXXXXX")"
PREFIX="$WORK/prefix"
hidden=()
restore() {
  for f in "${hidden[@]}"; do mv "$f.hidden-by-package-test" "$f"; done
  rm -rf "$WORK"
}
trap restore EXIT
fail() { echo "FAIL: $*"; exit 1; }

"$CMAKE" --install "$BUILD" --prefix "$PREFIX" >"$WORK/install.log" || { cat "$WORK/install.log"; fail "cmake --install"; }
for f in include/ejtune/ejtune.hpp include/ejtune/version.hpp include/ejtune/model/arm.hpp bin/ejtune; do
  test -e "$PREFIX/$f" || fail "not installed: $f"
done
config="$(find "$PREFIX" -name ejtuneConfig.cmake)"; test -n "$config" || fail "no ejtuneConfig.cmake"
plugins="$(dirname "$(find "$PREFIX" -name libejtune_urdfdom.so)")"; test -d "$plugins" || fail "no plug-ins"
module="$(find "$PREFIX" -name '_ejtune*.so')"  # none when configured with EJTUNE_PYTHON=OFF

# Hide the build tree's plug-ins: from here on only the prefix's can be found.
for f in "$BUILD"/libejtune_urdfdom.so "$BUILD"/libejtune_ipopt.so; do
  if [ -e "$f" ]; then mv "$f" "$f.hidden-by-package-test"; hidden+=("$f"); fi
done
unset EJTUNE_URDF_PLUGIN EJTUNE_IPOPT_PLUGIN EJTUNE_PLUGIN_DIR

"$CMAKE" -S "$SRC/tests/downstream" -B "$WORK/downstream" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$PREFIX" -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF >"$WORK/configure.log" 2>&1 \
  || { cat "$WORK/configure.log"; fail "downstream configure"; }
nice -n 5 "$CMAKE" --build "$WORK/downstream" >"$WORK/build.log" 2>&1 || { cat "$WORK/build.log"; fail "downstream build"; }
"$WORK/downstream/alpha_bracket" "$SRC/arms/seed-3r.yaml" "$SRC/tests/python/data/bad-mass.yaml" \
  "$SRC/arms/seed-3r-urdf.yaml" >"$WORK/out.txt" || { cat "$WORK/out.txt"; fail "alpha_bracket exited $?"; }
cat "$WORK/out.txt"
"$PY" - "$WORK/out.txt" "$PREFIX" <<'PYEOF'
import re, sys
import numpy as np
text, prefix = open(sys.argv[1]).read(), sys.argv[2]
m, l, g0 = [10.0, 7.5, 5.0], [1.0, 1.0, 1.0], 9.81
A = [m[j] * l[j] / 2 + l[j] * sum(m[j + 1:]) for j in range(3)]
alpha = max(np.linalg.eigvalsh(np.array([[g0 * sum(A[max(k, i):]) for i in range(3)] for k in range(3)])))
lo, hi = map(float, re.search(r"alpha in \[([^,]+), ([^\]]+)\] \(certified\)", text).groups())
assert lo <= alpha * (1 + 1e-12) and hi >= alpha * (1 - 1e-12), (lo, hi, alpha)
assert "bad-mass.yaml:6: field 'links[1].mass'" in text or re.search(r"bad-mass\.yaml:6: field '[^']*mass", text), text
assert re.search(r"field: \S*mass, line: 6", text), text
plugins = re.findall(r"plug-in: (\S+)", text)
assert plugins and all(p.startswith(prefix) for p in plugins), plugins
assert "SimulationOptions: field 'relative_tolerance': must be positive" in text, text
print("downstream: alpha bracket [%.17g, %.17g] holds %.13f; bad arm and plug-in from the prefix: ok" % (lo, hi, alpha))
PYEOF

if [ -z "$module" ]; then echo "package: ok (no Python module: EJTUNE_PYTHON=OFF)"; exit 0; fi
pydir="$(dirname "$(dirname "$module")")"
cd "$WORK"  # not the source tree: `import ejtune` must come from the prefix
# A sanitizer build (scripts/sanitize.sh): the uninstrumented interpreter must preload the
# sanitizers' runtimes before it loads the module (and its own allocations live to the end).
preload=()
if ldd "$module" 2> /dev/null | grep libasan > /dev/null; then  # not grep -q: SIGPIPE + pipefail
  preload=(env "LD_PRELOAD=$(c++ -print-file-name=libasan.so) $(c++ -print-file-name=libubsan.so)" ASAN_OPTIONS=detect_leaks=0)
fi
PYTHONPATH="$pydir" "${preload[@]}" "$PY" - "$SRC" "$PREFIX" <<'PYEOF'
import math, sys
import numpy as np
src, prefix = sys.argv[1], sys.argv[2]
import ejtune
assert ejtune.__file__.startswith(prefix), ejtune.__file__
a = ejtune.alpha(ejtune.load_arm(src + "/arms/seed-3r.yaml"))
assert a.lower <= 339.4365 + 1e-4 and a.upper >= 339.4365 - 1e-4, (a.lower, a.upper)
run = ejtune.simulate(ejtune.load_arm(src + "/arms/seed-3r.yaml"), kp=[600, 500, 400], kd=200, beta=0.47,
                      q0=[-math.pi / 2, 0, 0], qd=[math.pi / 4, 0, math.pi / 2], period=3.0, duration=30.0)
assert isinstance(run.t, np.ndarray) and run.q.shape == (len(run.t), 3) and run.converged
try:
    ejtune.load_arm(src + "/tests/python/data/bad-mass.yaml")
    raise SystemExit("bad arm accepted")
except ValueError as e:
    assert isinstance(e, ejtune.InputError) and "mass" in str(e) and e.line == 6, str(e)
urdf = ejtune.load_arm(src + "/arms/seed-3r-urdf.yaml")
stage1 = ejtune.tune(ejtune.load_arm(src + "/arms/seed-3r.yaml"), evaluations=1, time_budget=1, holdout=0,
                     max_horizon=20, no_global=True)
files = ejtune.loaded_plugins()
assert len(files) == 2 and all(f.startswith(prefix) for f in files), files
print("python from the prefix: alpha [%.10g, %.10g], %d samples, %d updates, plug-ins %s: ok"
      % (a.lower, a.upper, len(run.t), len(run.updates), ", ".join(f[len(prefix):] for f in files)))
PYEOF
echo "package: ok"
