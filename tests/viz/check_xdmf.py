#!/usr/bin/python3
"""Checks that an XDMF file opens the way ParaView's Xdmf3 reader needs (issue 8).

Without ParaView (too heavy for CI) this does what its reader relies on: the XML parses; the
root is a temporal collection of frames with increasing times; every HDF DataItem names an
existing HDF5 dataset whose shape equals the declared Dimensions and whose type matches
NumberType/Precision; topologies declare as many cells as their connectivity holds, and
every connectivity index is below the grid's number of points; node attributes have one value
per point, cell attributes one per cell. Prints a summary; exit status 1 on the first problem.

Usage: check_xdmf.py FILE.xdmf [--min-frames N] [--grids particles,rods,body_0]
Needs Debian's python3-h5py (scripts/install-deps.sh).
"""
import argparse
import os
import sys
import xml.etree.ElementTree as ET

import h5py
import numpy as np

KINDS = {("Float", "8"): "f8", ("Float", "4"): "f4", ("Int", "4"): "i4", ("Int", "8"): "i8",
         ("UInt", "4"): "u4", ("UChar", "1"): "u1", ("Char", "1"): "i1"}


def fail(message):
    print("check_xdmf: " + message, file=sys.stderr)
    sys.exit(1)


def load(item, folder, files):
    if item.get("Format") != "HDF":
        fail("DataItem %r is not Format=HDF" % (item.text,))
    ref = item.text.strip()
    if ":" not in ref:
        fail("DataItem %r does not read FILE:/DATASET" % ref)
    name, dataset = ref.split(":", 1)
    path = name if os.path.isabs(name) else os.path.join(folder, name)
    if path not in files:
        if not os.path.isfile(path):
            fail("DataItem %r: no file %s" % (ref, path))
        files[path] = h5py.File(path, "r")
    f = files[path]
    if dataset not in f:
        fail("DataItem %r: no dataset %s in %s" % (ref, dataset, path))
    d = f[dataset]
    dims = tuple(int(x) for x in item.get("Dimensions").split())
    if d.shape != dims:
        fail("DataItem %r: declared Dimensions %s, dataset has shape %s" % (ref, dims, d.shape))
    key = (item.get("NumberType", "Float"), item.get("Precision", "4"))
    if key not in KINDS:
        fail("DataItem %r: unknown NumberType/Precision %s" % (ref, key))
    if d.dtype.newbyteorder("=") != np.dtype(KINDS[key]).newbyteorder("="):
        fail("DataItem %r: declared %s, dataset holds %s" % (ref, key, d.dtype))
    return d[()]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("xdmf")
    ap.add_argument("--min-frames", type=int, default=2)
    ap.add_argument("--grids", default="particles")
    args = ap.parse_args()
    folder = os.path.dirname(os.path.abspath(args.xdmf))
    try:
        root = ET.parse(args.xdmf).getroot()
    except ET.ParseError as e:
        fail("%s: not well-formed XML: %s" % (args.xdmf, e))
    if root.tag != "Xdmf":
        fail("root element is %s, not Xdmf" % root.tag)
    domain = root.find("Domain")
    series = domain.find("Grid") if domain is not None else None
    if series is None or series.get("CollectionType") != "Temporal":
        fail("Domain/Grid is not a temporal collection")
    files = {}
    frames = series.findall("Grid")
    if len(frames) < args.min_frames:
        fail("%d frames, fewer than %d" % (len(frames), args.min_frames))
    wanted = [g for g in args.grids.split(",") if g]
    items = 0
    last_time = None
    for frame in frames:
        time = frame.find("Time")
        if time is None:
            fail("frame %s has no Time" % frame.get("Name"))
        t = float(time.get("Value"))
        if last_time is not None and not t > last_time:
            fail("frame %s: time %g does not increase" % (frame.get("Name"), t))
        last_time = t
        grids = {g.get("Name"): g for g in frame.findall("Grid")}
        for name in wanted:
            if name not in grids:
                fail("frame %s has no grid %s (it has %s)" % (frame.get("Name"), name, sorted(grids)))
        for name, grid in grids.items():
            where = "%s/%s" % (frame.get("Name"), name)
            geometry = grid.find("Geometry")
            if geometry is None or geometry.get("GeometryType") != "XYZ":
                fail(where + ": no XYZ geometry")
            xyz = load(geometry.find("DataItem"), folder, files)
            items += 1
            if xyz.ndim != 2 or xyz.shape[1] != 3 or not np.all(np.isfinite(xyz)):
                fail(where + ": geometry is not finite N x 3")
            points = xyz.shape[0]
            topology = grid.find("Topology")
            kind = topology.get("TopologyType")
            cells = int(topology.get("NumberOfElements"))
            if kind == "Polyvertex":
                if cells != points:
                    fail(where + ": %d vertices for %d points" % (cells, points))
            else:
                connectivity = load(topology.find("DataItem"), folder, files)
                items += 1
                per_cell = {"Polyline": int(topology.get("NodesPerElement", "0")), "Triangle": 3}.get(kind)
                if per_cell is None:
                    fail(where + ": unexpected topology " + kind)
                if connectivity.shape != (cells, per_cell):
                    fail(where + ": connectivity %s for %d cells of %d nodes" % (connectivity.shape, cells, per_cell))
                if connectivity.size and (connectivity.min() < 0 or connectivity.max() >= points):
                    fail(where + ": a connectivity index is outside the %d points" % points)
            for attribute in grid.findall("Attribute"):
                values = load(attribute.find("DataItem"), folder, files)
                items += 1
                expected = points if attribute.get("Center") == "Node" else cells
                if values.shape[0] != expected:
                    fail("%s: attribute %s has %d values, expected %d" %
                         (where, attribute.get("Name"), values.shape[0], expected))
                width = 3 if attribute.get("AttributeType") == "Vector" else 1
                if (values.shape[1] if values.ndim == 2 else 1) != width:
                    fail("%s: attribute %s is not %s" % (where, attribute.get("Name"), attribute.get("AttributeType")))
    print("check_xdmf: %s: %d frames (t = 0 .. %g s), %d data items resolve with their declared dimensions" %
          (args.xdmf, len(frames), last_time, items))


if __name__ == "__main__":
    main()
