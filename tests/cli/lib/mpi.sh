# Shared by tests/cli/mpi_*.sh: mpirun as the tests run it (CI has 2 cores and runs as root), a
# skip only when mpirun is absent or the build was configured without MPI (a missing plug-in in
# a build with MPI fails), and the JSON comparison with timings stripped.
# Expects EJTUNE and WORK set; defines MPIRUN (an array), same_json FILE FILE.
if ! command -v mpirun > /dev/null; then
  echo "SKIP: mpirun not found (scripts/install-deps.sh installs openmpi-bin)"
  exit 77  # CTest's SKIP_RETURN_CODE (tests/CMakeLists.txt): shown as skipped, not passed
fi
if grep -q "^EJTUNE_MPI:BOOL=OFF" "$(dirname "$EJTUNE")/CMakeCache.txt" 2> /dev/null; then
  echo "SKIP: this build was configured with -DEJTUNE_MPI=OFF"
  exit 77
fi
if [[ ! -e "$(dirname "$EJTUNE")/libejtune_mpi.so" ]]; then
  echo "FAIL: $(dirname "$EJTUNE")/libejtune_mpi.so is missing in a build with MPI (rebuild: ninja -C $(dirname "$EJTUNE"))"
  exit 1
fi
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
# A sanitizer build (scripts/sanitize.sh): OpenMPI keeps its allocations to the end of the process.
if ldd "$EJTUNE" "$(dirname "$EJTUNE")/libejtune_mpi.so" 2> /dev/null | grep libasan > /dev/null; then  # not grep -q: SIGPIPE + pipefail
  export ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0"
fi
# --oversubscribe: more ranks than cores; the TMPDIR for OpenMPI's session files stays short.
MPIRUN=(mpirun --oversubscribe --mca btl self,vader)

# The two JSON files are equal apart from timings, the rank count and the report's path (and the
# keys of a third argument, comma-separated: what a run differs in by design).
same_json() {
  /usr/bin/python3 - "$1" "$2" "${3:-}" <<'PYEOF'
import json, sys
timing = {"seconds", "simulation_seconds", "ranks", "report"} | set(filter(None, sys.argv[3].split(",")))
def strip(x):
    if isinstance(x, dict):
        return {k: strip(v) for k, v in x.items() if k not in timing}
    if isinstance(x, list):
        return [strip(v) for v in x]
    return x
a, b = (strip(json.load(open(p))) for p in sys.argv[1:3])
def first_difference(a, b, where="$"):
    if type(a) != type(b):
        return where
    if isinstance(a, dict):
        for k in sorted(set(a) | set(b)):
            if k not in a or k not in b:
                return f"{where}.{k}"
            d = first_difference(a[k], b[k], f"{where}.{k}")
            if d:
                return d
        return None
    if isinstance(a, list):
        if len(a) != len(b):
            return f"{where} (length {len(a)} vs {len(b)})"
        for i, (x, y) in enumerate(zip(a, b)):
            d = first_difference(x, y, f"{where}[{i}]")
            if d:
                return d
        return None
    return None if a == b else f"{where}: {a!r} vs {b!r}"
d = first_difference(a, b)
if d:
    sys.exit(f"differ at {d}")
PYEOF
}
