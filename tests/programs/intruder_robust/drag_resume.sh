#!/usr/bin/env bash
# drag_resume.sh DRAG INTRUDER WORK: a drag killed with SIGKILL and resumed ends bit-identical
# (kill_resume.sh with the drag's flags, in WORK/drag), and the intruder program refuses the
# drag's checkpoint in one line naming the program that wrote it: a checkpoint is resumed only by a
# program of the same simulation type.
set -euo pipefail
drag=$1 intruder=$2 work=$3
here=$(dirname "$0")
rm -rf "$work/drag"
mkdir -p "$work/drag"
cp "$work/bed.data" "$work/drag/bed.data"
"$here/kill_resume.sh" "$drag" "$work/drag" --speed 0.1 --ramp-time 0.01

if "$intruder" --bed "$work/drag/bed.data" --frequency 10 --duration 0.08 --quiet --no-plots --out "$work/drag/other" \
     --checkpoint "$work/drag/other.checkpoint" --resume "$work/drag/full.checkpoint" 2> "$work/drag/other.err"; then
  echo "FAIL: the intruder program resumed a drag's checkpoint" >&2
  exit 1
fi
expected="^intruder: --resume: .*full.checkpoint: a checkpoint of a 'drag' run: continue it with drag --resume "
if [[ $(wc -l < "$work/drag/other.err") -ne 1 ]] || ! grep -q "$expected" "$work/drag/other.err"; then
  echo "FAIL: expected one line matching '$expected', got:" >&2
  cat "$work/drag/other.err" >&2
  exit 1
fi
echo "drag: kill/resume identical; the intruder program refuses its checkpoint: $(cat "$work/drag/other.err")"
