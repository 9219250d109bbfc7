#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# End-to-end timings of one job, wardtone against the tools people would
# otherwise use: read a Radiance picture, apply one global scale and the sRGB
# transfer function, write an 8-bit PNG. Every tool gets the scale factor that
# wardtone's Ward analysis chose, so all of them do the same arithmetic on the
# same pixels. Prints Markdown tables on standard output, progress on
# standard error.
#
# usage: bench/end_to_end.sh [--quick] [--runs N] [--build DIR] [--keep DIR]
#          [--sizes "WxH ..."] [--flat-sizes "WxH ..."] [--baseline DIR]
#   --quick       small pictures and 3 runs, to check the script (also WARDTONE_E2E_QUICK=1)
#   --runs N      runs of each tool on each picture (default 5), alternating tools
#   --build DIR   where wardtone and bench/wardtone_make_bench_picture were built (default build)
#   --keep DIR    keep pictures, outputs and logs in DIR instead of a temporary folder
#   --sizes       pictures of the peer comparison (default 4096x2048 16384x8192)
#   --flat-sizes  pictures of the cost-per-megapixel check (default 1, 8, 32 and 128 Mpx)
#   --baseline DIR  another build of wardtone, timed as one more peer in every table
#                 (alternating with this one), for the ratios of a change
set -euo pipefail
export LC_ALL=C

script_dir=$(cd "$(dirname "$0")" && pwd)
source_dir=$(dirname "$script_dir")
build_dir=$source_dir/build
runs=5
keep=""
baseline_dir=""
sizes="4096x2048 16384x8192"
flat_sizes="1024x1024 4096x2048 8192x4096 16384x8192"
quick=${WARDTONE_E2E_QUICK:-0}
sizes_given=0
flat_given=0
runs_given=0

usage() { sed -n '/^# usage:/,/^set -euo/p' "$0" | sed '$d; s/^# \{0,1\}//' >&2; exit 2; }
while [ $# -gt 0 ]; do
  case $1 in
    --quick) quick=1 ;;
    --runs) runs=${2:?}; runs_given=1; shift ;;
    --build) build_dir=${2:?}; shift ;;
    --keep) keep=${2:?}; shift ;;
    --sizes) sizes=${2:?}; sizes_given=1; shift ;;
    --flat-sizes) flat_sizes=${2:?}; flat_given=1; shift ;;
    --baseline) baseline_dir=${2:?}; shift ;;
    -h|--help) usage ;;
    *) echo "end_to_end.sh: unknown argument '$1'" >&2; usage ;;
  esac
  shift
done
if [ "$quick" = 1 ]; then
  [ $sizes_given = 1 ] || sizes="512x256 1024x512"
  [ $flat_given = 1 ] || flat_sizes="256x128 512x256 1024x512 2048x1024"
  [ $runs_given = 1 ] || runs=3
fi
case $runs in ''|*[!0-9]*|0) echo "end_to_end.sh: --runs takes a positive whole number" >&2; exit 2 ;; esac

wardtone=$build_dir/wardtone
generator=$build_dir/bench/wardtone_make_bench_picture
vips_peer=$build_dir/bench/wardtone_vips_peer
baseline=""
[ -z "$baseline_dir" ] || baseline=$baseline_dir/wardtone
for program in "$wardtone" "$generator" $baseline; do
  [ -x "$program" ] || { echo "end_to_end.sh: $program not found; build first (see docs/PERFORMANCE.md)" >&2; exit 1; }
done
gnu_time=/usr/bin/time
[ -x "$gnu_time" ] || { echo "end_to_end.sh: $gnu_time (GNU time) not found: peak memory is not measured" >&2; gnu_time=""; }

if [ -n "$keep" ]; then
  mkdir -p "$keep"
  work=$(cd "$keep" && pwd)
else
  work=$(mktemp -d "${TMPDIR:-/tmp}/wardtone_e2e.XXXXXX")
  trap 'rm -rf "$work"' EXIT
fi
log() { echo "end_to_end.sh: $*" >&2; }
failures=0

json_number() {  # KEY FILE: a top-level number of a JSON file
  if command -v jq >/dev/null; then
    jq -e ".$1" "$2"
  elif command -v python3 >/dev/null; then
    python3 -c 'import json, sys; print(repr(float(json.load(open(sys.argv[2]))[sys.argv[1]])))' "$1" "$2"
  else
    echo "end_to_end.sh: reading wardtone's report needs jq or python3" >&2
    return 1
  fi
}

median() { sort -g | awk '{ v[NR] = $1 } END { if (NR == 0) exit 1; print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
calc() { awk "BEGIN { printf \"%.${2:-3}f\", $1 }"; }
width_of() { echo "${1%x*}"; }
height_of() { echo "${1#*x}"; }
megapixels() { calc "$(width_of "$1") * $(height_of "$1") / 1e6" 2; }

# Peak resident memory of one command, through GNU time, into the file "$rss_file".
measured() {
  if [ -n "$gnu_time" ]; then
    "$gnu_time" -f %M -o "$rss_file.$1" "${@:2}"
  else
    "${@:2}"
  fi
}

# The job, one function a tool: INPUT OUTPUT SCALE, where SCALE is what the
# tool must multiply the values it reads by to reach wardtone's linear
# display values.
job_wardtone() { measured 1 "$wardtone" --quiet "$1" -o "$2"; }
# The peers' deflate settings (zlib level 2, Sub filter) rather than
# wardtone's default igzip deflate: the same compression work.
job_wardtone_level2() { measured 1 "$wardtone" --quiet "$1" -o "$2" --png-level 2; }
# The same job by the --baseline build.
job_baseline() { measured 1 "$baseline" --quiet "$1" -o "$2"; }
# libvips (bench/vips_peer.c): sequential read, vips_linear1, vips_colourspace
# from scRGB to sRGB, vips_pngsave with zlib level 1 and the Sub filter.
job_vips() { measured 1 "$vips_peer" "$1" "$2" "$3"; }
# ImageMagick reads RGBE as linear RGB, 1.0 stored = QuantumRange, EXPOSURE
# ignored. The 8-bit PNG clamps as wardtone's channel clipping does (an
# explicit -clamp changes no pixel). -quality 21: zlib level 2 with the Sub
# filter, wardtone's PNG settings.
# Debian's policy.xml caps pictures at 16K pixels a side and the pixel cache
# at 256 MiB of memory (beyond it, disk): a policy of our own lifts both, so
# that the 16384-pixel picture runs, and in memory, as the other tools do.
# pfstools writes PNG through ImageMagick too.
export MAGICK_CONFIGURE_PATH=$work/imagemagick
job_imagemagick() {
  measured 1 convert-im6.q16hdri "$1" -evaluate Multiply "$3" -colorspace sRGB -depth 8 -quality 21 "$2"
}
mkdir -p "$work/imagemagick"
cat >"$work/imagemagick/policy.xml" <<'POLICY'
<policymap>
  <policy domain="resource" name="width" value="64KP"/>
  <policy domain="resource" name="height" value="64KP"/>
  <policy domain="resource" name="area" value="4GP"/>
  <policy domain="resource" name="memory" value="64GiB"/>
  <policy domain="resource" name="map" value="64GiB"/>
  <policy domain="resource" name="disk" value="64GiB"/>
</policymap>
POLICY
# OpenImageIO reads the stored values as they are (EXPOSURE only as metadata).
# png:filter 16 is PNG_FILTER_SUB.
job_oiiotool() {
  measured 1 oiiotool "$1" --mulc "$3" --colorconvert linear sRGB -d uint8 \
    --attrib:type=int png:compressionLevel 2 --attrib:type=int png:filter 16 -o "$2"
}
# pfstools divides by EXPOSURE on reading (not by 179). pfsgamma -g 1 is the
# scale alone; it marks the stream display-referred, so pfsoutimgmagick is
# told to apply sRGB itself (pfsabsolute instead makes it write a picture of
# 166 colours). Three processes, each holding the whole frame: the memory
# reported is their sum.
job_pfstools() {
  measured 1 pfsin --quiet "$1" | measured 2 pfsgamma --mul "$3" -g 1 |
    measured 3 pfsout "$2" --srgb --bit-depth=8 --quality=21
}

peers=(wardtone_level2 vips imagemagick oiiotool pfstools)
[ -z "$baseline" ] || peers=(baseline "${peers[@]}")
declare -A peer_program=([wardtone_level2]="$wardtone" [baseline]="$baseline" [vips]="$vips_peer" [imagemagick]=convert-im6.q16hdri [oiiotool]=oiiotool [pfstools]=pfsin)
declare -A peer_label=([wardtone_level2]="wardtone --png-level 2" [baseline]="wardtone, --baseline build" [vips]="libvips (bench/vips_peer.c)" [imagemagick]="ImageMagick 6 HDRI" [oiiotool]="OpenImageIO oiiotool" [pfstools]="pfstools")
declare -A peer_needs=([pfstools]="pfsgamma pfsout pfsoutimgmagick")
installed() {
  local program
  for program in "${peer_program[$1]}" ${peer_needs[$1]:-}; do command -v "$program" >/dev/null || return 1; done
}

# run TOOL INPUT OUTPUT SCALE TAG: one timed run; appends seconds and peak
# RSS (KiB) to $work/TAG.seconds and .rss; a failure is counted, logged and kept.
run() {
  local tool=$1 input=$2 output=$3 scale=$4 tag=$5 start end status
  rss_file=$work/$tag.rss_run
  rm -f "$output" "$rss_file".*
  # Each run writes a new file: replacing one makes ext4 flush it to disk
  # on close (auto_da_alloc), which would time the disk, not the tool.
  start=$EPOCHREALTIME
  set +e
  "job_$tool" "$input" "$output" "$scale" 2>"$work/$tag.stderr"
  status=$?
  set -e
  end=$EPOCHREALTIME
  if [ $status -ne 0 ] || [ ! -s "$output" ]; then
    failures=$((failures + 1))
    echo "$status" >"$work/$tag.failed"
    [ $status -ne 0 ] || status="0 but no output"
    log "$tool failed (exit $status) on $(basename "$input"):"
    tail -5 "$work/$tag.stderr" >&2
    return 0
  fi
  calc "$end - $start" 4 >>"$work/$tag.seconds"
  echo >>"$work/$tag.seconds"
  if [ -n "$gnu_time" ]; then
    cat "$rss_file".* | awk '{ s += $1 } END { print s }' >>"$work/$tag.rss"
  fi
}

seconds_of() { [ -s "$work/$1.seconds" ] && median <"$work/$1.seconds"; }
rss_of() { [ -s "$work/$1.rss" ] && sort -n "$work/$1.rss" | tail -1 | awk '{ printf "%.0f", $1 / 1024 }'; }

picture() {  # SIZE: the benchmark picture of that size, made once
  local path=$work/picture_$1.hdr
  if [ ! -s "$path" ]; then
    log "making $(basename "$path")"
    "$generator" "$path" "$(width_of "$1")" "$(height_of "$1")"
  fi
  echo "$path"
}

# Mean absolute difference from wardtone's output, in 8-bit codes (the
# peers keep the file's primaries, wardtone converts them to sRGB).
difference() {
  # compare holds both pictures in floats: skipped for the largest pictures.
  command -v compare >/dev/null && [ "$3" -le 16777216 ] || { echo "-"; return; }
  local normalised
  normalised=$(compare -metric MAE "$1" "$2" null: 2>&1 | sed -n 's/.*(\([0-9.e+-]*\)).*/\1/p') || true
  [ -n "$normalised" ] && calc "$normalised * 255" 2 || echo "-"
}

echo "# wardtone end to end, $(date -u +%Y-%m-%d)"
echo
echo "Job: Radiance RGBE in, one global scale (wardtone's Ward n), sRGB, 8-bit PNG out."
echo "Machine: $(nproc) CPUs, $(lscpu | sed -n 's/^Model name: *//p' | head -1), load before: $(cut -d' ' -f1-3 /proc/loadavg)."
echo "Medians of $runs runs, tools alternating; wall time."
echo

# --- Peers -------------------------------------------------------------------
echo "## wardtone and its peers"
echo
echo "| picture | tool | median s | Mpx/s | peak RSS MiB | PNG MiB | peer/ours | MAE vs ours (codes) |"
echo "|---|---|---:|---:|---:|---:|---:|---:|"
largest_size=""
largest_rss=""
for size in $sizes; do
  input=$(picture "$size")
  report=$work/report_$size.json
  "$wardtone" --quiet "$input" -o "$work/report_$size.png" --report - >"$report"
  n=$(json_number n "$report")
  exposure=$(json_number exposure "$report")
  # Radiance: cd/m² = stored * 179 / EXPOSURE and display = n * cd/m².
  scale_stored=$(calc "$n * 179 / $exposure" 12)
  scale_exposed=$(calc "$n * 179" 12)
  declare -A scale_for=([wardtone_level2]=$scale_stored [baseline]=1 [vips]=$scale_stored [imagemagick]=$scale_stored [oiiotool]=$scale_stored [pfstools]=$scale_exposed)
  log "$size: n = $n, EXPOSURE = $exposure, scale on stored values $scale_stored"
  for ((r = 1; r <= runs; ++r)); do
    log "$size: run $r of $runs"
    run wardtone "$input" "$work/out_${size}_wardtone.png" 1 "${size}_wardtone"
    for peer in "${peers[@]}"; do
      installed "$peer" || continue
      run "$peer" "$input" "$work/out_${size}_$peer.png" "${scale_for[$peer]}" "${size}_$peer"
    done
  done
  ours=$(seconds_of "${size}_wardtone") || { log "wardtone failed on $size"; exit 1; }
  mpx=$(megapixels "$size")
  for tool in wardtone "${peers[@]}"; do
    tag=${size}_$tool
    label=${peer_label[$tool]:-wardtone}
    if [ "$tool" != wardtone ] && ! installed "$tool"; then
      echo "| $size | $label | not installed | | | | | |"
      continue
    fi
    if ! seconds=$(seconds_of "$tag"); then
      echo "| $size | $label | failed (exit $(cat "$work/$tag.failed")) | | | | | |"
      continue
    fi
    failed_note=""
    [ -e "$work/$tag.failed" ] && failed_note=" (some runs failed)"
    output=$work/out_${size}_$tool.png
    png_mib=$(calc "$(stat -c %s "$output") / 1048576" 1)
    ratio="1"
    mae="0"
    if [ "$tool" != wardtone ]; then
      ratio="$(calc "$seconds / $ours" 2)×"
      mae=$(difference "$work/out_${size}_wardtone.png" "$output" $(($(width_of "$size") * $(height_of "$size"))))
    fi
    echo "| $size | $label | $(calc "$seconds" 3)$failed_note | $(calc "$mpx / $seconds" 1) | $(rss_of "$tag" || echo -) | $png_mib | $ratio | $mae |"
  done
  largest_size=$size
  largest_rss=$(rss_of "${size}_wardtone" || true)
done
echo
echo "peer/ours above 1: ours is that many times faster. Scale on stored values: n·179/EXPOSURE (libvips, ImageMagick, oiiotool),"
echo "n·179 for pfstools (which divides by EXPOSURE itself). Commands:"
echo
echo '```'
echo "wardtone --quiet IN.hdr -o OUT.png"
echo "wardtone_vips_peer IN.hdr OUT.png S   # bench/vips_peer.c"
echo "convert-im6.q16hdri IN.hdr -evaluate Multiply S -colorspace sRGB -depth 8 -quality 21 OUT.png"
echo "oiiotool IN.hdr --mulc S --colorconvert linear sRGB -d uint8 --attrib:type=int png:compressionLevel 2 --attrib:type=int png:filter 16 -o OUT.png"
echo "pfsin --quiet IN.hdr | pfsgamma --mul S -g 1 | pfsout OUT.png --srgb --bit-depth=8 --quality=21"
echo '```'
echo
echo "ImageMagick and pfsout (which writes PNG through ImageMagick) run with MAGICK_CONFIGURE_PATH naming a policy"
echo "that lifts Debian's limits of 16000 pixels a side and 256 MiB of pixel cache."
if [ -n "$largest_rss" ]; then
  echo
  verdict="met"
  [ "$largest_rss" -le 256 ] || verdict="NOT met"
  echo "wardtone's peak RSS on $largest_size: $largest_rss MiB (target on 16384x8192: ≤ 256 MiB; $verdict here)."
fi
echo

# --- Cost per megapixel ----------------------------------------------------------
echo "## wardtone's cost per megapixel"
echo
echo "| picture | Mpx | median s | s per Mpx | per-Mpx ratio to the smallest | peak RSS MiB | --baseline s (ratio) |"
echo "|---|---:|---:|---:|---:|---:|---:|"
smallest=""
for size in $flat_sizes; do
  input=$(picture "$size")
  for ((r = 1; r <= runs; ++r)); do
    run wardtone "$input" "$work/flat_$size.png" 1 "flat_$size"
    [ -z "$baseline" ] || run baseline "$input" "$work/flat_base_$size.png" 1 "flat_base_$size"
  done
  if ! seconds=$(seconds_of "flat_$size"); then
    echo "| $size | $(megapixels "$size") | failed (exit $(cat "$work/flat_$size.failed")) | | | |"
    continue
  fi
  per_mpx=$(calc "$seconds / $(megapixels "$size")" 4)
  [ -n "$smallest" ] || smallest=$per_mpx
  base_column="-"
  if [ -n "$baseline" ] && base_seconds=$(seconds_of "flat_base_$size"); then
    base_column="$(calc "$base_seconds" 3) ($(calc "$base_seconds / $seconds" 2)×)"
  fi
  echo "| $size | $(megapixels "$size") | $(calc "$seconds" 3) | $per_mpx | $(calc "$per_mpx / $smallest" 2) | $(rss_of "flat_$size" || echo -) | $base_column |"
done
echo

# --- Start-up and an OpenEXR frame ----------------------------------------------
# The fixed cost of a run (wardtone --version, an 8x8 picture) and a 1920x1080
# HALF PIZ OpenEXR frame (issue #19), 10 times the runs for the short ones.
tiny=$work/picture_8x8.hdr
[ -s "$tiny" ] || "$generator" "$tiny" 8 8
frame=$work/frame_1920x1080_piz.exr
[ -s "$frame" ] || { log "making $(basename "$frame")"; "$generator" "$frame" 1920 1080; }
job_version() { measured 1 "$wardtone" --version >"$2"; }
job_version_baseline() { measured 1 "$baseline" --version >"$2"; }
echo "## Start-up and an OpenEXR frame"
echo
echo "| job | wardtone median s | --baseline median s | baseline/ours |"
echo "|---|---:|---:|---:|"
for item in "version:--version:$((10 * runs))" "tiny:8x8 Radiance → PNG:$((10 * runs))" "frame:1920x1080 HALF PIZ OpenEXR → PNG:$runs"; do
  IFS=: read -r key label count <<<"$item"
  for ((r = 1; r <= count; ++r)); do
    case $key in
      version) run version "" "$work/version.txt" 1 version
        [ -z "$baseline" ] || run version_baseline "" "$work/version_base.txt" 1 version_base ;;
      tiny) run wardtone "$tiny" "$work/tiny.png" 1 tiny; [ -z "$baseline" ] || run baseline "$tiny" "$work/tiny_base.png" 1 tiny_base ;;
      frame) run wardtone "$frame" "$work/frame.png" 1 frame; [ -z "$baseline" ] || run baseline "$frame" "$work/frame_base.png" 1 frame_base ;;
    esac
  done
  ours=$(seconds_of "$key" || echo "")
  theirs=$([ -z "$baseline" ] || seconds_of "${key}_base" || echo "")
  ratio="-"
  [ -z "$ours" ] || [ -z "$theirs" ] || ratio="$(calc "$theirs / $ours" 2)×"
  echo "| $label | ${ours:+$(calc "$ours" 4)} | ${theirs:+$(calc "$theirs" 4)} | $ratio |"
done
echo

# --- Threads -------------------------------------------------------------------
if "$wardtone" --help 2>&1 | grep -q -- '--threads'; then
  size=${sizes%% *}
  input=$(picture "$size")
  job_wardtone_one_thread() { measured 1 "$wardtone" --quiet --threads 1 "$1" -o "$2"; }
  for ((r = 1; r <= runs; ++r)); do
    run wardtone_one_thread "$input" "$work/threads1_$size.png" 1 "threads1_$size"
    run wardtone "$input" "$work/threads_default_$size.png" 1 "threads_default_$size"
  done
  echo "## wardtone's threads ($size)"
  echo
  echo "| threads | median s | speed-up |"
  echo "|---|---:|---:|"
  if one=$(seconds_of "threads1_$size") && all=$(seconds_of "threads_default_$size"); then
    echo "| 1 | $(calc "$one" 3) | 1 |"
    echo "| default ($(nproc) CPUs) | $(calc "$all" 3) | $(calc "$one / $all" 2)× |"
  else
    echo "| failed | | |"
  fi
  echo
else
  echo "wardtone has no --threads option: no thread scaling measured."
  echo
fi

if [ $failures -gt 0 ]; then
  log "$failures run(s) failed; see the tables and the messages above"
  exit 1
fi
