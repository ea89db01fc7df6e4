#!/usr/bin/env bash
# Reproduces the paper's section 7: runs every study of config/paper/ into results/paper/,
# draws the figures into docs/figures/<study>/ and writes docs/validation.md
# (tools/validation_report). About 5 minutes on 2 cores. MPI is used when mpirun works:
# HS_PAPER_NP=2 (default: 1) spreads each study over that many processes.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh build --buildtype=release -Dwerror=true
np=${HS_PAPER_NP:-1}
mkdir -p results/paper docs/figures
launch=()
if [ "$np" -gt 1 ]; then
  launch=(mpirun --oversubscribe --allow-run-as-root -n "$np")
fi
# per-run figures for the runs the paper draws; the others get the study figures only
declare -A figures=(
  [rigid]="depth_001" [steel_depths]="depth_001 depth_002 depth_003 depth_004"
  [steel_thickness]="h0_000 h0_004" [steel_threshold]="h0_002 h0_003" [aluminium]=""
  [gfp_fig10]="gfp_fig10" [gfp_soft]="modes50 caption" [gfp_slow]="depth10 depth25"
  [gfp_velocity]="V_002 V_004" [convergence]="")
for cfg in config/paper/*.cfg; do
  name=$(basename "$cfg" .cfg)
  echo "paper: $name" >&2
  rc=0
  "${launch[@]}" ./build/hydroshell run "$cfg" -o "results/paper/$name.h5" --force --quiet \
    > "results/paper/$name.txt" || rc=$?
  # 3: some run failed, which the report shows; anything else stops the reproduction
  if [ "$rc" -ne 0 ] && [ "$rc" -ne 3 ]; then cat "results/paper/$name.txt" >&2; exit "$rc"; fi
  rm -rf "docs/figures/$name"
  # shellcheck disable=SC2086 # the run names are words
  /usr/bin/python3 tools/plot "results/paper/$name.h5" -o "docs/figures/$name" --per-run ${figures[$name]:-} >/dev/null
done
/usr/bin/python3 tools/validation_report results/paper docs/validation.md
