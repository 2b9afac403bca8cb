#!/usr/bin/env python3
"""The real LAMMPS reads a bed saved by `intruder --save-bed` and sees the same particles.

Usage: lammps_round_trip.py BED.data WORKDIR LMP [LAMMPS_BED_INPUT]
LAMMPS (atom_style sphere, dimension 2) reads BED.data and dumps id, type, mass, diameter, x, y,
vx, vy, omegaz at full precision; every value must equal the file's (masses: 4/3 pi r^3 rho, to
1e-12). With LAMMPS_BED_INPUT (the project's reference input, walls at xlo/xhi, floor at ylo) it
also runs 20 steps on the bed. Exit 77 (skipped) when LMP is empty or missing, but exit 1
(failed) when the environment has CI=true: CI installs LAMMPS (tools/install-deps). Stdlib only.
"""
import math
import os
import subprocess
import sys


def fail(message):
    print("lammps_round_trip: " + message, file=sys.stderr)
    sys.exit(1)


def read_bed(path):
    """Atoms and Velocities sections of a data file: id -> dict."""
    atoms, section = {}, None
    with open(path) as f:
        for line in f:
            text = line.split("#")[0].strip()
            if not text:
                continue
            if text in ("Atoms", "Velocities"):
                section = text
                continue
            fields = text.split()
            if section == "Atoms" and len(fields) >= 7:
                i = int(fields[0])
                atoms[i] = {"type": int(fields[1]), "diameter": float(fields[2]), "density": float(fields[3]),
                            "x": float(fields[4]), "y": float(fields[5])}
            elif section == "Velocities" and len(fields) == 7:
                i = int(fields[0])
                atoms[i].update(vx=float(fields[1]), vy=float(fields[2]), omegaz=float(fields[6]))
    return atoms


def main():
    bed, work, lmp = sys.argv[1], sys.argv[2], sys.argv[3]
    reference = sys.argv[4] if len(sys.argv) > 4 else ""
    if not lmp or not os.path.exists(lmp):
        if os.environ.get("CI") == "true":
            fail("FAIL: LAMMPS (lmp) is not installed, and CI=true requires it (tools/install-deps installs Debian's lammps)")
        print("lammps_round_trip: LAMMPS (lmp) is not installed: skipped (Debian package 'lammps')")
        return 77
    os.makedirs(work, exist_ok=True)
    with open(os.path.join(work, "in.read"), "w") as f:
        f.write("units si\ndimension 2\natom_style sphere\nboundary f fm p\nread_data %s\n"
                "write_dump all custom lammps.dump id type mass diameter x y vx vy omegaz "
                "modify format float %%.17g\n" % os.path.abspath(bed))
    r = subprocess.run([lmp, "-in", "in.read", "-log", "none", "-screen", "lmp.out"], cwd=work)
    if r.returncode != 0:
        fail("lmp failed to read %s (see %s)" % (bed, os.path.join(work, "lmp.out")))
    ours = read_bed(bed)
    with open(os.path.join(work, "lammps.dump")) as f:
        lines = f.read().splitlines()
    start = next(k for k, l in enumerate(lines) if l.startswith("ITEM: ATOMS"))
    names = lines[start].split()[2:]
    dumped = [dict(zip(names, map(float, l.split()))) for l in lines[start + 1:] if l.strip()]
    if len(dumped) != len(ours):
        fail("LAMMPS read %d atoms, the file has %d" % (len(dumped), len(ours)))
    intruders = 0
    for a in dumped:
        o = ours[int(a["id"])]
        intruders += int(a["type"]) == 2
        if int(a["type"]) != o["type"]:
            fail("atom %d: type %d, file %d" % (a["id"], a["type"], o["type"]))
        mass = o["density"] * 4.0 / 3.0 * math.pi * (o["diameter"] / 2) ** 3
        if abs(a["mass"] - mass) > 1e-12 * mass:
            fail("atom %d: LAMMPS mass %r, the file's 4/3 pi r^3 rho = %r" % (a["id"], a["mass"], mass))
        for k in ("diameter", "x", "y", "vx", "vy", "omegaz"):
            if a[k] != o[k]:
                fail("atom %d: LAMMPS %s = %r, the file has %r" % (a["id"], k, a[k], o[k]))
    if intruders != 1:
        fail("LAMMPS sees %d intruders (type 2), expected 1" % intruders)
    if reference and os.path.exists(reference):
        r = subprocess.run([lmp, "-in", reference, "-var", "data", os.path.abspath(bed), "-var", "nsteps", "20",
                            "-var", "dt", "1e-6", "-log", "none", "-screen", "lmp.run.out"], cwd=work)
        if r.returncode != 0:
            fail("LAMMPS's reference input failed on the bed (see %s)" % os.path.join(work, "lmp.run.out"))
    print("lammps_round_trip: LAMMPS reads %s: %d atoms, types, masses, diameters, positions and velocities agree"
          % (bed, len(dumped)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
