#!/usr/bin/env bash
# The main job: set up, build (release), evaluate the model for the paper's steel shell.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh build --buildtype=release -Dwerror=true
exec ./build/hydroshell-demo "$@"
