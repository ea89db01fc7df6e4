#!/usr/bin/env bash
# tests/fuzz/run.sh FUZZER KIND SOURCE_ROOT HYDROSHELL: runs a libFuzzer target for
# $HS_FUZZ_SECONDS (default 45) on its corpus (kept in the build folder, seeded from config/ or from small results
# files HYDROSHELL writes) and prints one PASS or FAIL line with the number of inputs tried.
# A crash, a sanitizer report, a leak or a hang (-timeout) is a FAIL naming the input saved
# under fuzz-artifacts/.
set -uo pipefail
fuzzer=$1 kind=$2 src=$3 exe=$4 seconds=${HS_FUZZ_SECONDS:-45}
corpus="$PWD/fuzz-corpus-$kind" art="$PWD/fuzz-artifacts/$kind"
mkdir -p "$corpus" "$art"
if [ "$kind" = config ]; then
  find "$src/config" -name '*.cfg' -exec cp {} "$corpus/" \;
  printf 'defaults = {\n  @include "inc.cfg"\n};\n--8<--\nshell = { thickness = "4 mm"; };\n' >"$corpus/seed-include.cfg"
  printf 'defaults = {\n  @include "sub/a.cfg"\n};\n' >"$corpus/seed-nested.cfg"
  printf 'sweeps = ( { name = "s"; vary = ( { key = "shell.thickness"; from = "3 mm"; to = "4 mm"; steps = 3; },\n  { key = "impact.velocity"; values = ["1 m/s", "2 m/s"]; } ); spacing = "log"; } );\n' >"$corpus/seed-sweep.cfg"
  dict=(-dict="$src/tests/fuzz/config.dict")
else
  # small results files: a shard, a plain batch with a failed run, an interrupted .partial
  work=$(mktemp -d)
  printf '%s\n' 'defaults = { model = { structure = "rigid"; }; solver = { end_time = "0.2 ms"; };' \
    '  output = { sample_interval = "0.05 ms"; }; };' \
    'runs = ( { name = "r"; }, { name = "e"; model = { structure = "elastic"; modes = 2; };' \
    '  output = { probe_angles = ["0 deg"]; snapshot_times = ["0.1 ms"]; snapshot_points = 3; }; },' \
    '  { name = "f"; model = { structure = "elastic"; modes = 2; }; solver = { max_steps = 2; }; } );' >"$work/s.cfg"
  "$exe" run "$work/s.cfg" --shard 0/1 -o "$corpus/seed-shard.h5" --quiet >/dev/null 2>&1
  "$exe" run "$work/s.cfg" -o "$corpus/seed-plain.h5" --quiet >/dev/null 2>&1
  "$exe" run "$work/s.cfg" --only r -o "$corpus/seed-one.h5" --quiet >/dev/null 2>&1
  # the shard with a damaged superblock, which salvage repairs in its copy: one bit (the root
  # group's address 0x30 made 0x20) and all 48 bytes zeroed
  cp "$corpus/seed-shard.h5" "$corpus/seed-super-bit.h5"
  printf '\x20' | dd of="$corpus/seed-super-bit.h5" bs=1 seek=36 conv=notrunc status=none
  cp "$corpus/seed-shard.h5" "$corpus/seed-super-zero.h5"
  dd if=/dev/zero of="$corpus/seed-super-zero.h5" bs=48 count=1 conv=notrunc status=none
  rm -rf "$work"
  dict=()
fi
max=$(find "$corpus" -type f -printf '%s\n' | sort -n | tail -1)
export LSAN_OPTIONS="${LSAN_OPTIONS:+$LSAN_OPTIONS:}suppressions=$src/tests/lsan.supp"
# A damaged length of a variable-length string makes HDF5 1.10 allocate that length (up to
# 4 GiB) inside H5Dread before it finds the heap object shorter: beyond 1 GiB malloc returns NULL
# here, as it would on a machine without the memory, and HDF5 then fails the read, which the
# reader reports as damage (found by this fuzzer in a 120 s run).
export ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}max_allocation_size_mb=1024:allocator_may_return_null=1"
log="$PWD/fuzz-$kind.log"
"$fuzzer" -max_total_time="$seconds" -timeout=20 -rss_limit_mb=2048 -max_len="$max" -print_final_stats=1 \
  -artifact_prefix="$art/" "${dict[@]}" "$corpus" >"$log" 2>&1
rc=$?
runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1)
files=$(find "$corpus" -type f | wc -l)
if [ $rc -eq 0 ]; then
  echo "PASS fuzz $kind: ${runs:-?} inputs in $seconds s, no crash, leak or hang (corpus $files files)"
else
  echo "FAIL fuzz $kind (exit $rc) after ${runs:-?} inputs; the input is in $art:"
  grep -E 'ERROR|SUMMARY|Test unit written|==ERROR' "$log" | head -20
  exit 1
fi
