#!/usr/bin/env bash
# Installs the Debian packages ejtune needs (if missing), then configures and builds it in
# build/ (Release). Safe to re-run: only what changed is rebuilt.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release > build.log 2>&1 || { cat build.log; exit 1; }
cmake --build build -j "$(nproc)" >> build.log 2>&1 || { tail -n 60 build.log; exit 1; }
echo "build: ok (log in build.log)" >&2
