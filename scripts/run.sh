#!/usr/bin/env bash
# The main job: set up, build (release), run the study of config/default.cfg into default.h5
# (replacing an earlier default.h5: this script is the demonstration; `hydroshell run` itself
# never overwrites without --force) and print its summary table.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh build --buildtype=release -Dwerror=true
./build/hydroshell run config/default.cfg --force "$@"
./build/hydroshell info default.h5
