#!/usr/bin/env bash
# installed_plots.sh BUILD-DIR BED WORK: `cmake --install` into a prefix, the prefix moved elsewhere;
# the installed intruder finds its plotting script relative to itself and draws rise.png and
# snapshots.png. A python that is not there, or that fails, gives a warning that says so (not a
# raw wait status), and the run still exits 0 with its data.
set -uo pipefail
build=$1 bed=$2 work=$3
rm -rf "$work"
mkdir -p "$work"
cmake --install "$build" --prefix "$work/prefix" > "$work/install.log" || { echo "FAIL: cmake --install" >&2; exit 1; }
mv "$work/prefix" "$work/moved"
tool="$work/moved/bin/intruder"
[[ -x $tool && -f $work/moved/share/talus/plot_intruder.py ]] || { echo "FAIL: intruder or its plotting script not installed" >&2; exit 1; }
args=(--bed "$bed" --amplitude 0.2 --frequency 5 --duration 0.005 --snapshots 2 --quiet)
failures=0
(cd / && env -u INTRUDER_PLOT_SCRIPT "$tool" "${args[@]}" --out "$work/run") || { echo "FAIL: the installed intruder failed" >&2; failures=1; }
for picture in rise.png snapshots.png; do
  [[ -s $work/run/$picture ]] || { echo "FAIL: the installed, moved intruder drew no $picture" >&2; failures=1; }
done
err=$(INTRUDER_PYTHON=/nonexistent/python3 "$tool" "${args[@]}" --out "$work/no-python" 2>&1)
rc=$?
[[ $rc -eq 0 && -s $work/no-python/trajectory.csv ]] || { echo "FAIL: without python: exit $rc" >&2; failures=1; }
[[ $err == "intruder: warning: the plotting script's python /nonexistent/python3 is not an executable file; no pictures" ]] ||
  { echo "FAIL: without python, unexpected message: $err" >&2; failures=1; }
# A python that starts but fails: its exit status in words, not a raw wait status.
printf '#!/bin/sh\nexit 3\n' > "$work/failing-python"
chmod +x "$work/failing-python"
err=$(INTRUDER_PYTHON="$work/failing-python" "$tool" "${args[@]}" --out "$work/failing" 2>&1)
[[ $err == "intruder: warning: the plotting script failed (exit status 3); no pictures" ]] ||
  { echo "FAIL: a failing python, unexpected message: $err" >&2; failures=1; }
[[ $failures -eq 0 ]] && echo "installed into a prefix, moved: the pictures drawn; a missing python named: $err"
exit $failures
