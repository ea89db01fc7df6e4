#!/usr/bin/env bash
# scripts/build.sh DIR [meson options...]: configures DIR (again, from scratch, when the options
# or the compiler $CC differ from those it was configured with), then builds it.
set -euo pipefail
dir=$1; shift
cd "$(dirname "$0")/.."
want="CC=${CC:-} $*"
stamp="$dir/.hydroshell-options"
if [ ! -f "$dir/build.ninja" ] || [ "$(cat "$stamp" 2>/dev/null)" != "$want" ]; then
  if [ -f "$dir/build.ninja" ]; then
    # a wipe keeps the old options, which fails once one of them is gone: then from scratch
    meson setup --wipe "$dir" "$@" >"$dir.setup.log" 2>&1 ||
      { rm -rf "$dir" && meson setup "$dir" "$@" >"$dir.setup.log" 2>&1; } || { cat "$dir.setup.log" >&2; exit 1; }
  else
    meson setup "$dir" "$@" >"$dir.setup.log" 2>&1 || { cat "$dir.setup.log" >&2; exit 1; }
  fi
  printf '%s' "$want" >"$stamp"
fi
ninja -C "$dir" >"$dir.build.log" 2>&1 || { cat "$dir.build.log" >&2; exit 1; }
