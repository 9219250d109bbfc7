#!/usr/bin/env bash
# Byte-for-byte comparison of two wardtone builds:
#
#   tools/compare_outputs.sh OLD_WARDTONE NEW_WARDTONE [DATA_DIR]
#
# Runs both programs over the same corpus with the same options and compares
# every file each run writes, its standard output, standard error and exit
# status. Prints one line per case ("same" or "DIFFERENT: what differs"), then
# "N passed, M failed"; exits 1 when any case differs, 2 on a usage error.
#
# Corpus: sample/daylit_room.hdr plus every HDR picture under DATA_DIR
# (default ../shared/data beside the repository; see its SOURCES.md) except
# malformed/, whose files only test error paths. The sample, and data pictures
# of at most FULL_CASES_MAX_PIXELS pixels (default 65536), get every case;
# bigger pictures get the default case and the extras only, which keeps a run
# over the whole corpus (60 pictures, 579 cases) to about 5 minutes on a busy
# 2-core machine.
#
# The one value normalised away is the report's "seconds" (wall-clock time).
# The HTML page holds no time-dependent value (checked: two runs of one build
# give the same bytes), so it is compared as written.
#
# Environment: KEEP_WORK=1 keeps the work folder (it is kept anyway when a
# case differs, so the differing files can be inspected).
set -euo pipefail
export LC_ALL=C  # one sort order for the file lists; the same locale for both programs

usage() {
  echo "usage: $0 OLD_WARDTONE NEW_WARDTONE [DATA_DIR]" >&2
  exit 2
}
if [ $# -lt 2 ] || [ $# -gt 3 ]; then usage; fi

repo=$(cd "$(dirname "$0")/.." && pwd)
# Absolute paths: every run happens inside its own folder (see run_side).
old=$(realpath -e "$1") || usage
new=$(realpath -e "$2") || usage
for program in "$old" "$new"; do
  [ -x "$program" ] || { echo "$0: $program is not executable" >&2; exit 2; }
done
data_given=$([ $# -eq 3 ] && echo yes || echo no)
data=${3:-$repo/../shared/data}
full_cases_max_pixels=${FULL_CASES_MAX_PIXELS:-65536}

inputs=("$repo/sample/daylit_room.hdr")
if [ -d "$data" ]; then
  data=$(realpath "$data")
  # Every format the readers take (they tell formats by content, so the
  # extensions only select the picture files among SOURCES.md and the like).
  while IFS= read -r -d '' file; do inputs+=("$file"); done < <(
    find "$data" -path "$data/malformed" -prune -o -type f \
      \( -iname '*.hdr' -o -iname '*.pic' -o -iname '*.exr' -o -iname '*.pfm' -o -iname '*.tif' -o -iname '*.tiff' \) \
      -print0 | sort -z)
elif [ "$data_given" = yes ]; then
  echo "$0: $data is not a folder" >&2
  exit 2
else
  echo "$0: warning: no $data, comparing the sample only" >&2
fi

work=$(mktemp -d "${TMPDIR:-/tmp}/wardtone-compare-XXXXXX")
failed=0
passed=0
cleanup() {
  if [ "$failed" -eq 0 ] && [ "${KEEP_WORK:-0}" != 1 ]; then rm -rf "$work"; else echo "outputs kept in $work" >&2; fi
}
trap cleanup EXIT

# normalise_report REPORT SIZE_FILE: prints the report without its "seconds"
# key, as Python's repr of the parsed JSON: keys keep their order and numbers
# their exact text (kept as strings, so 1e5 and 100000.0 still differ); only
# the whitespace between tokens is not compared. A file that is not JSON is
# printed unchanged, so it is still compared byte for byte. Writes the
# picture's "width height" into SIZE_FILE on the way (one Python start, not
# two more), for the fixation case.
normalise_report() {
  python3 -c '
import json, sys
raw = open(sys.argv[1], "rb").read()
number = lambda text: ("number", text)
try:
    value = json.loads(raw, object_pairs_hook=lambda pairs: [(k, v) for k, v in pairs if k != "seconds"],
                       parse_float=number, parse_int=number, parse_constant=number)
except ValueError:
    sys.stdout.buffer.write(raw)
    sys.exit()
sys.stdout.write(repr(value) + "\n")
fields = dict(value) if isinstance(value, list) and all(isinstance(p, tuple) for p in value) else {}
size = [fields.get(k, ("", "")) for k in ("width", "height")]
if all(kind == "number" and text.isdigit() for kind, text in size):
    open(sys.argv[2], "w").write(" ".join(text for _, text in size) + "\n")
' "$1" "$2"
}

# run_side PROGRAM FOLDER INPUT ARGS...: runs one program inside FOLDER/out,
# so that the relative output names (which the report and the messages
# repeat) are the same for both programs, and keeps its stdout, stderr and
# exit status beside that folder. Few processes per case: on a loaded machine
# each fork costs more than a run of the program on a small picture.
run_side() {
  local program=$1 folder=$2
  shift 2
  local status=0
  (cd "$folder/out" && exec "$program" "$@") >"$folder/stdout" 2>"$folder/stderr" </dev/null || status=$?
  echo "$status" >"$folder/status"
  # The normalised copy sits beside the report; the raw report is left out of
  # the comparison (diff --exclude below).
  if [ -f "$folder/out/r.json" ]; then
    normalise_report "$folder/out/r.json" "$work/size" >"$folder/out/r.json.normalised"
  fi
}

# run_case NAME INPUT ARGS...: one case, both programs, one line of output.
run_case() {
  local name=$1 input=$2
  shift 2
  case_number=$((case_number + 1))
  local folder="$work/$case_number"
  mkdir -p "$folder/old/out" "$folder/new/out"
  run_side "$old" "$folder/old" "$input" "$@"
  run_side "$new" "$folder/new" "$input" "$@"
  # One diff over the two folders: files written by one program only ("Only
  # in"), and every other file byte for byte ("Files ... differ").
  local differences
  differences=$(diff -rq --exclude=r.json "$folder/old" "$folder/new" 2>&1 || true)
  local label="${input#"$repo/"}"
  label="${label#"$data/"}"
  if [ -z "$differences" ]; then
    passed=$((passed + 1))
    printf 'same       %s %s\n' "$label" "$name"
    passed_folders+=("$folder")
  else
    failed=$((failed + 1))
    # The old program once more: when it differs from its own first run, the
    # difference need not come from the new program, and the line says so.
    # Still a failure: wardtone promises the same bytes on every run.
    mkdir -p "$folder/old-again/out"
    run_side "$old" "$folder/old-again" "$input" "$@"
    local note=''
    if ! diff -rq --exclude=r.json "$folder/old" "$folder/old-again" >/dev/null 2>&1; then
      note=' [the old program differs from itself too: see old-again]'
    fi
    printf 'DIFFERENT  %s %s: %s%s (in %s)\n' "$label" "$name" "$(short_names "$folder" "$differences")" "$note" \
      "$folder"
  fi
}

# short_names FOLDER DIFF_OUTPUT: diff -rq's lines as names alone, comma
# separated: "stderr", "out/out.png", "only in old/out: v.png".
short_names() {
  sed -e "s#^Files $1/old/\([^ ]*\) and .* differ\$#\1#" \
    -e "s#^Only in $1/\(old\|new\)/\?\(.*\): #only in \1/\2: #" <<<"$2" | paste -sd, - | sed 's/,/, /g'
}

# half_below N: (N - 1) / 2, written with ".5" when it is not whole.
half_below() {
  local twice=$(($1 - 1))
  if ((twice % 2)); then printf '%d.5' $((twice / 2)); else printf '%d' $((twice / 2)); fi
}

started=$(date +%s)
case_number=0
for input in "${inputs[@]}"; do
  passed_folders=()
  # The extras first: their report gives the size for the fixation case.
  : >"$work/size"
  run_case extras "$input" -o out.png --visibility v.png --falsecolor f.png --html h.html --report r.json
  width='' height=''
  read -r width height <"$work/size" || true
  run_case default "$input" -o out.png

  # Big pictures get the two cases above only: the option cases below change
  # per-pixel arithmetic and the writers, which small pictures exercise just
  # as well, and on the big ones they would take most of the run time.
  if [ "$input" = "$repo/sample/daylit_room.hdr" ] ||
    { [ -n "$width" ] && [ $((width * height)) -le "$full_cases_max_pixels" ]; }; then
    for method in ward mean ferwerda; do run_case "--method $method" "$input" -o out.png --method "$method"; done
    for extension in jpg tif ppm pgm exr hdr; do run_case "-o out.$extension" "$input" -o "out.$extension"; done
    run_case "--bits 16" "$input" -o out.png --bits 16
    run_case "--encode gamma=2.2" "$input" -o out.png --encode gamma=2.2
    run_case "--encode linear" "$input" -o out.png --encode linear
    run_case "--clip hue" "$input" -o out.png --clip hue
    for adapt in logmean median 25; do run_case "--adapt $adapt" "$input" -o out.png --adapt "$adapt"; done
    if [ -n "$width" ]; then
      # The picture's centre: whole numbers are pixel centres, so (w-1)/2.
      centre="$(half_below "$width"),$(half_below "$height")"
      run_case "--fixation $centre" "$input" -o out.png --fixation "$centre"
    fi
  fi
  rm -rf "${passed_folders[@]}"  # keep only what differs
done

echo "$passed passed, $failed failed (${#inputs[@]} inputs, $(($(date +%s) - started)) s)"
[ "$failed" -eq 0 ]
