"""Reads talus's VTK frames with VTK's own XML reader and checks counts and values.

Usage: read_with_vtk.py SAMPLE_DIR (written by io_vtk_sample). Exit 77 = skipped (no vtk module),
but exit 1 (failed) when the environment has CI=true: CI installs python3-vtk9 (tools/install-deps).
"""
import math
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

N = 25


def check(condition, message):
    if not condition:
        print("FAIL: " + message, file=sys.stderr)
        sys.exit(1)


def read_frame(path):
    reader = vtkXMLPolyDataReader()
    reader.SetFileName(path)
    reader.Update()
    check(reader.GetErrorCode() == 0, f"{path}: VTK reader error code {reader.GetErrorCode()}")
    return reader.GetOutput()


def check_frame(path, time):
    poly = read_frame(path)
    check(poly.GetNumberOfPoints() == N, f"{path}: {poly.GetNumberOfPoints()} points, expected {N}")
    check(poly.GetNumberOfVerts() == N, f"{path}: {poly.GetNumberOfVerts()} vertices, expected {N}")
    data = poly.GetPointData()
    for name, components in [("diameter", 1), ("radius", 1), ("velocity", 3), ("angular_velocity", 3),
                             ("force", 3), ("torque", 3), ("mass", 1), ("material", 1), ("id", 1)]:
        array = data.GetArray(name)
        check(array is not None, f"{path}: no point array '{name}'")
        check(array.GetNumberOfComponents() == components, f"{path}: '{name}' has {array.GetNumberOfComponents()} components")
        check(array.GetNumberOfTuples() == N, f"{path}: '{name}' has {array.GetNumberOfTuples()} tuples")
    for i in range(N):
        x = poly.GetPoint(i)
        check(x == (0.01 * i, 0.02 * i, 0.0), f"{path}: point {i} at {x}")
        r = 0.001 * (1 + i % 3)
        check(data.GetArray("diameter").GetValue(i) == 2 * r, f"{path}: diameter {i}")
        check(data.GetArray("velocity").GetTuple3(i) == (0.1 * i, -0.2, 0.0), f"{path}: velocity {i}")
        check(data.GetArray("angular_velocity").GetTuple3(i) == (0.0, 0.0, 0.5 * i), f"{path}: angular velocity {i}")
        check(data.GetArray("force").GetTuple3(i) == (float(i), 2.0 * i, 0.0), f"{path}: force {i}")
        check(data.GetArray("material").GetValue(i) == i % 2, f"{path}: material {i}")
        check(data.GetArray("id").GetValue(i) == i, f"{path}: id {i}")
        mass = 4.0 / 3.0 * math.pi * r * r * r * 2500.0
        check(abs(data.GetArray("mass").GetValue(i) - mass) <= 1e-15 * mass, f"{path}: mass {i}")
    stored_time = poly.GetFieldData().GetArray("TimeValue").GetValue(0)
    check(stored_time == time, f"{path}: TimeValue {stored_time}, expected {time}")


def check_collection(directory, name, times):
    root = ET.parse(os.path.join(directory, name + ".pvd")).getroot()
    check(root.get("type") == "Collection", f"{name}.pvd is not a Collection")
    sets = root.find("Collection").findall("DataSet")
    check([float(s.get("timestep")) for s in sets] == times, f"{name}.pvd times {[s.get('timestep') for s in sets]}")
    for s, t in zip(sets, times):
        check_frame(os.path.join(directory, s.get("file")), t)


def main():
    directory = sys.argv[1]
    check_collection(directory, "ascii", [0.0, 0.5])
    check_collection(directory, "binary", [0.5])
    print(f"vtkXMLPolyDataReader read ascii and binary frames of {N} points with exact values")


main()
