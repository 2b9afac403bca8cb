"""Reads the intruder run's ParaView output (OUT/particles.pvd, OUT/vtk/*.vtp) with VTK's own XML
reader and checks it against the run's LAMMPS dump (same frames, same particles, same numbers).

Usage: read_frames.py OUT. Exit 77 = skipped (no vtk module: install Debian's python3-vtk9),
but exit 1 (failed) when the environment has CI=true: CI installs python3-vtk9 (tools/install-deps).
"""
import os
import sys
import xml.etree.ElementTree as ET

try:
    from vtkmodules.vtkIOXML import vtkXMLPolyDataReader
except ImportError:
    if os.environ.get("CI") == "true":
        print("FAIL: /usr/bin/python3 has no 'vtk' module, and CI=true requires it (tools/install-deps installs python3-vtk9)",
              file=sys.stderr)
        sys.exit(1)
    print("SKIPPED: /usr/bin/python3 has no 'vtk' module (install Debian's python3-vtk9)", file=sys.stderr)
    sys.exit(77)


def fail(message):
    print("FAIL: " + message, file=sys.stderr)
    sys.exit(1)


def dump_frames(path):
    """{timestep: {id: (x, y, vx, vy)}} from a LAMMPS text dump."""
    frames, lines = {}, open(path).read().split("\n")
    i = 0
    while i < len(lines):
        if lines[i] == "ITEM: TIMESTEP":
            step = int(lines[i + 1])
            n = int(lines[i + 3])
            columns = lines[i + 8].split()[2:]
            atoms = {}
            for row in lines[i + 9:i + 9 + n]:
                v = dict(zip(columns, row.split()))
                atoms[int(v["id"])] = (float(v["x"]), float(v["y"]), float(v["vx"]), float(v["vy"]))
            frames[step] = atoms
            i += 9 + n
        else:
            i += 1
    return frames


out = sys.argv[1]
datasets = ET.parse(os.path.join(out, "particles.pvd")).getroot().find("Collection").findall("DataSet")
dump = dump_frames(os.path.join(out, "particles.dump"))
steps = sorted(dump)
if len(datasets) != len(steps) or len(datasets) < 2:
    fail(f"{len(datasets)} VTK frames, {len(steps)} dump frames")
for dataset, step in zip(datasets, steps):
    path = os.path.join(out, dataset.get("file"))
    reader = vtkXMLPolyDataReader()
    reader.SetFileName(path)
    reader.Update()
    if reader.GetErrorCode() != 0:
        fail(f"{path}: reader error {reader.GetErrorCode()}")
    poly = reader.GetOutput()
    n = poly.GetNumberOfPoints()
    atoms = dump[step]
    if n != len(atoms) or poly.GetNumberOfVerts() != n:
        fail(f"{path}: {n} points, {poly.GetNumberOfVerts()} vertices, the dump has {len(atoms)}")
    data = poly.GetPointData()
    arrays = {}
    for name, components in [("diameter", 1), ("velocity", 3), ("angular_velocity", 3), ("force", 3), ("material", 1), ("id", 1)]:
        a = data.GetArray(name)
        if a is None or a.GetNumberOfComponents() != components or a.GetNumberOfTuples() != n:
            fail(f"{path}: array {name} missing or of the wrong shape")
        arrays[name] = a
    time = poly.GetFieldData().GetArray("TimeValue").GetValue(0)
    if time != float(dataset.get("timestep")):
        fail(f"{path}: TimeValue {time}, the .pvd says {dataset.get('timestep')}")
    for i in range(n):
        x, y, _ = poly.GetPoint(i)
        vx, vy, _ = arrays["velocity"].GetTuple3(i)
        if atoms[int(arrays["id"].GetValue(i)) + 1] != (x, y, vx, vy):
            fail(f"{path}: particle {i} differs from the dump")
        if not arrays["diameter"].GetValue(i) > 0:
            fail(f"{path}: particle {i} has diameter {arrays['diameter'].GetValue(i)}")
print(f"vtk: {len(datasets)} frames of {n} particles read, equal to the dump frames")
