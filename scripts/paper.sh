#!/usr/bin/env bash
# Reproduces the paper's section 7 under both readings of its rigid motion: runs every study of
# config/paper/ as written (impact.motion = "free": the shell falls with the impact speed as its
# initial speed) into results/paper/, and again with impact.motion = "constant_velocity" (its
# centre of mass held at the impact speed) into results/paper/imposed/; draws the figures into
# docs/figures/<study>/ and docs/figures/imposed/<study>/ and writes docs/validation.md
# (tools/validation_report). MPI is used when mpirun works: HS_PAPER_NP=2 (default: 1) spreads
# each study over that many processes. The studies with `maps` (thresholds and adaptive maps)
# take most of the time (docs/validation.md, "Thresholds and maps", gives each study's time from
# results/paper/timing.txt); HS_PAPER_MAPS=0 leaves them out (an earlier run's results stay, and
# the report says they were not rerun). A config that says "paper.sh: free reading only" gets no
# imposed-speed twin.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh build --buildtype=release -Dwerror=true
np=${HS_PAPER_NP:-1}
mkdir -p results/paper/imposed docs/figures/imposed
launch=()
if [ "$np" -gt 1 ]; then
  launch=(mpirun --oversubscribe --allow-run-as-root -n "$np")
fi
# per-run figures for the runs the paper draws; the others get the study figures only
declare -A figures=(
  [rigid]="depth_001" [steel_depths]="depth_001 depth_002 depth_003 depth_004"
  [steel_thickness]="h0_000 h0_004" [steel_threshold]="h0_002 h0_003" [aluminium]=""
  [gfp_fig10]="gfp_fig10" [gfp_soft]="modes50 caption" [gfp_slow]="depth10 depth25"
  [gfp_velocity]="V_002 V_004" [convergence]="" [steel_capture]="N25_004 N35_011"
  [gfp_depth15]="" [gfp_thick3]="" [deep_water_steel]="wagner layer_004" [deep_water_gfp]="wagner"
  [steel_threshold_depth]="" [aluminium_map]="" [gfp_map]="" [steel_capture_map]="")
maps=${HS_PAPER_MAPS:-1}
timing=results/paper/timing.txt
: >"$timing"
# run_study CONFIG RESULTS_DIR FIGURES_DIR
run_study() {
  local cfg=$1 res=$2 figs=$3 name rc=0
  name=$(basename "$cfg" .cfg)
  echo "paper: $res/$name" >&2
  local t0=$SECONDS
  "${launch[@]}" ./build/hydroshell run "$cfg" -o "$res/$name.h5" --force --quiet > "$res/$name.txt" || rc=$?
  # study, reading, wall seconds, processes: read by tools/validation_report
  echo "$name $([ "$res" = results/paper ] && echo free || echo imposed) $((SECONDS - t0)) $np" >>"$timing"
  # 3: some run failed, which the report shows; anything else stops the reproduction
  if [ "$rc" -ne 0 ] && [ "$rc" -ne 3 ]; then cat "$res/$name.txt" >&2; exit "$rc"; fi
  rm -rf "$figs/$name"
  # shellcheck disable=SC2086 # the run names are words
  /usr/bin/python3 tools/plot "$res/$name.h5" -o "$figs/$name" --per-run ${figures[$name]:-} >/dev/null
}
for cfg in config/paper/*.cfg; do
  name=$(basename "$cfg" .cfg)
  if [ "$maps" = 0 ] && grep -q '^maps = (' "$cfg"; then
    # an earlier run's results, if any, stay for the report (which says they were not rerun)
    echo "paper: $cfg has maps: left out (HS_PAPER_MAPS=0)" >&2
    continue
  fi
  run_study "$cfg" results/paper docs/figures
  if grep -q 'paper.sh: free reading only' "$cfg"; then
    rm -f "results/paper/imposed/$name.h5"
    continue
  fi
  # The imposed-speed twin: the same file with its one motion setting changed (the results
  # file keeps the text it was run from in /config).
  if [ "$(grep -c 'motion = "free";' "$cfg")" != 1 ]; then
    echo "paper: $cfg must set impact.motion = \"free\" exactly once" >&2
    exit 1
  fi
  sed 's/motion = "free";/motion = "constant_velocity";/' "$cfg" > "results/paper/imposed/$name.cfg"
  run_study "results/paper/imposed/$name.cfg" results/paper/imposed docs/figures/imposed
done
/usr/bin/python3 tools/validation_report results/paper docs/validation.md
