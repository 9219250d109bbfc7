#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Frames per second of a sequence job, wardtone against ffmpeg: renderer-like
# OpenEXR frames (half floats, PIZ, absolute units) to 8-bit sRGB PNG
# frames. ffmpeg gets the job as its own filters do it: its EXR decoder,
# zscale to linear light, tonemap's linear curve with wardtone's scale
# factor of the first frame (179 n: the frames' stored values are 1/179 of
# cd/m²), zscale to the sRGB curve, PNG. wardtone runs --sequence with its
# default temporal adaptation. Tools alternate run by run; the table gives
# each one's median wall time, frames a second, the ratio, and peak memory
# (GNU time's maximum resident set), for the sequence and for one twice as
# long (memory must not grow with the length).
#
# usage: bench/sequence_vs_ffmpeg.sh [--build DIR] [--frames N] [--size WxH] [--runs R] [--keep DIR]
set -euo pipefail
export LC_ALL=C

script_dir=$(cd "$(dirname "$0")" && pwd)
build_dir=$(dirname "$script_dir")/build
frames=48
size=1920x1080
runs=3
keep=""
while [ $# -gt 0 ]; do
  case $1 in
    --build) build_dir=${2:?}; shift ;;
    --frames) frames=${2:?}; shift ;;
    --size) size=${2:?}; shift ;;
    --runs) runs=${2:?}; shift ;;
    --keep) keep=${2:?}; shift ;;
    *) sed -n '/^# usage:/p' "$0" | sed 's/^# //' >&2; exit 2 ;;
  esac
  shift
done
wardtone=$build_dir/wardtone
make_frames=$build_dir/bench/wardtone_make_bench_frames
for program in "$wardtone" "$make_frames"; do
  [ -x "$program" ] || { echo "sequence_vs_ffmpeg.sh: $program not found; build first" >&2; exit 1; }
done
# 77: a peer is missing, which CTest's smoke run counts as skipped.
command -v ffmpeg >/dev/null || { echo "sequence_vs_ffmpeg.sh: ffmpeg not found (apt-get install ffmpeg)" >&2; exit 77; }
[ -x /usr/bin/time ] || { echo "sequence_vs_ffmpeg.sh: /usr/bin/time (GNU time) not found (apt-get install time)" >&2; exit 77; }
width=${size%x*}
height=${size#*x}

work=${keep:-$(mktemp -d)}
mkdir -p "$work"
[ -n "$keep" ] || trap 'rm -rf "$work"' EXIT
long=$((2 * frames))
echo "making $long frames of $size in $work" >&2
mkdir -p "$work/in"
"$make_frames" "$work/in/f_{:04d}.exr" "$width" "$height" "$long"
last=$((frames - 1))
long_last=$((long - 1))

scale=$("$wardtone" "$work/in/f_0000.exr" -o "$work/first.png" --report - |
  sed -n 's/.*"n": *\([0-9.eE+-]*\).*/\1/p' | head -1 | awk '{ printf "%.9g", 179 * $1 }')
filters="zscale=tin=linear:t=linear:npl=100,format=gbrpf32le,tonemap=tonemap=linear:param=$scale:desat=0:peak=1,zscale=tin=linear:t=iec61966-2-1,format=rgb24"

# Each command: wall seconds (from the clock: GNU time's are in hundredths)
# and peak kB on one line, nothing when the command failed (it says why).
timed() {
  local start end
  start=$(date +%s.%N)
  /usr/bin/time -f "%M" -o "$work/peak" "$@" >/dev/null 2>"$work/stderr" ||
    { echo "sequence_vs_ffmpeg.sh: $1 failed:" >&2; cat "$work/stderr" >&2; exit 1; }
  end=$(date +%s.%N)
  echo "$(awk -v s="$start" -v e="$end" 'BEGIN { printf "%.4f", e - s }') $(tail -1 "$work/peak")"
}
run_wardtone() { rm -rf "$work/out"; mkdir -p "$work/out"
  timed "$wardtone" --sequence "$work/in/f_%04d.exr" --frames "0-$1" -o "$work/out/w_%04d.png"; }
run_ffmpeg() { rm -rf "$work/out"; mkdir -p "$work/out"
  timed ffmpeg -v error -y -start_number 0 -i "$work/in/f_%04d.exr" -frames:v "$(($1 + 1))" -vf "$filters" \
    -start_number 0 "$work/out/ff_%04d.png"; }

declare -A wall memory
for run in $(seq "$runs"); do
  for tool in wardtone ffmpeg; do
    for length in "$last" "$long_last"; do
      echo "run $run: $tool, $((length + 1)) frames" >&2
      read -r seconds kilobytes < <("run_$tool" "$length") || true
      [ -n "${seconds:-}" ] || exit 1  # timed said why
      wall[$tool,$length]+="$seconds "
      memory[$tool,$length]+="$kilobytes "
    done
  done
done
median() { tr ' ' '\n' | grep . | sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
most() { tr ' ' '\n' | grep . | sort -g | tail -1; }

echo "| tool | frames | median wall, s | frames/s | peak memory, MiB |"
echo "|---|---:|---:|---:|---:|"
for length in "$last" "$long_last"; do
  for tool in wardtone ffmpeg; do
    seconds=$(echo "${wall[$tool,$length]}" | median)
    echo "| $tool | $((length + 1)) | $seconds | $(awk -v n=$((length + 1)) -v s="$seconds" 'BEGIN { printf "%.2f", n / s }') |" \
         "$(echo "${memory[$tool,$length]}" | most | awk '{ printf "%.1f", $1 / 1024 }') |"
  done
done
w=$(echo "${wall[wardtone,$last]}" | median)
f=$(echo "${wall[ffmpeg,$last]}" | median)
echo
echo "wardtone's throughput is $(awk -v w="$w" -v f="$f" 'BEGIN { printf "%.2f", f / w }')× ffmpeg's ($frames frames of $size, $runs runs, $(nproc) cores)."
