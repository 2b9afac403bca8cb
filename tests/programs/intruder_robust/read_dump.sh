#!/usr/bin/env bash
# read_dump.sh WORK: LAMMPS's read_dump reads the run's particles.dump (every frame's positions
# and velocities into the bed's atoms); exit 77 (skipped) without lmp, but exit 1 (failed) when
# the environment has CI=true: CI installs LAMMPS (tools/install-deps), so its absence is an error.
set -euo pipefail
work=$1
lmp=${TALUS_LMP:-$(command -v lmp || true)}
if [[ -z $lmp || $lmp == none ]]; then
  if [[ ${CI:-} == true ]]; then
    echo "FAIL: LAMMPS (lmp) is not installed, and CI=true requires it (tools/install-deps installs Debian's lammps)" >&2
    exit 1
  fi
  echo "SKIPPED: LAMMPS (lmp) is not installed" >&2
  exit 77
fi
dir="$work/lmp"
rm -rf "$dir"
mkdir -p "$dir"
cp "$work/bed.data" "$dir/bed.data"
cp "$work/full/particles.dump" "$dir/particles.dump"
steps=$(awk '/ITEM: TIMESTEP/ {getline; print}' "$dir/particles.dump")
{
  echo "units si"
  echo "dimension 2"
  echo "atom_style sphere"
  echo "boundary f fm p"
  echo "read_data bed.data"
  for s in $steps; do echo "read_dump particles.dump $s x y vx vy box yes"; done
  echo "write_dump all custom after.dump id x y vx vy modify format float %.17g"
} > "$dir/in.lmp"
(cd "$dir" && "$lmp" -in in.lmp -log none -screen lmp.out) || { cat "$dir/lmp.out" >&2; exit 1; }
# The last frame read must be the dump's last frame, exactly.
last=$(echo "$steps" | tail -1)
python_check=$(awk -v last="$last" '
  FNR == 1 { file++ }
  file == 1 && /ITEM: TIMESTEP/ { getline; frame = $1 }
  file == 1 && frame == last && /^[0-9]+ [0-9]+ / { x[$1] = $3; y[$1] = $4 }
  file == 2 && /^[0-9]+ / && NF == 5 { n++; if ($2 + 0 != x[$1] + 0 || $3 + 0 != y[$1] + 0) bad++ }
  END { printf "%d %d", n, bad }' "$dir/particles.dump" "$dir/after.dump")
read -r n bad <<<"$python_check"
echo "read_dump: $(echo "$steps" | wc -w) frames read; last frame: $n atoms, $bad differ"
[[ $n -gt 200 && $bad -eq 0 ]]
