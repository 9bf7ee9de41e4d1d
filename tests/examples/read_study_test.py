#!/usr/bin/python3
"""Issue 21, part 4: examples/python/read_study.py against a small study made by demcal.

    /usr/bin/python3 tests/examples/read_study_test.py --demcal build/release/runner/demcal --source .

Makes a two-point tensile study on the quick preset with snapshots (under a second of
simulation), runs the example script on it, and checks what it prints against what demcal
itself reads from the same files: the results table against `demcal results --format json`,
the series against `demcal export --series --format csv`, the last snapshot frame's positions
against `demcal export --vtk`. Then it checks docs/python.md: every ```python block is a piece
of the script, and every `python3 examples/python/read_study.py ...` line of its ```sh blocks
runs (from a folder holding demcal.db, with demcal on the PATH). Registered in ctest by
tests/CMakeLists.txt; exits non-zero with a message on the first failure.
"""
import argparse
import csv
import io
import json
import os
import re
import shlex
import shutil
import subprocess
import sys
import tempfile

STUDY = {
    "name": "py-example",
    "scenario": "tensile",
    "preset": "quick",
    "sweep": {"grid": {"max_strain": [0.02, 0.04]}},
    "snapshots": {"frames": 3},
}
PYTHON = "/usr/bin/python3"  # Debian's, which has python3-pandas and python3-h5py
SCRIPT = "examples/python/read_study.py"


def fail(message):
    sys.exit(f"read_study_test: {message}")


def run(command, cwd, env=None):
    r = subprocess.run(command, cwd=cwd, env=env, capture_output=True, text=True)
    if r.returncode != 0:
        fail(f"{' '.join(command)} exited {r.returncode}:\n{r.stdout}{r.stderr}")
    return r.stdout


def g6(value):
    return format(value, ".6g")


def expect(output, text, why):
    if text not in output:
        fail(f"{why}: '{text}' is not in the script's output:\n{output}")


def vtk_points(path):
    """The POINTS of a legacy binary VTK file (big-endian doubles), as [(x, y, z), ...]."""
    import struct
    data = open(path, "rb").read()
    m = re.search(rb"POINTS (\d+) double\n", data)
    if m is None:
        fail(f"no POINTS in {path}")
    n = int(m.group(1))
    values = struct.unpack(f">{3 * n}d", data[m.end():m.end() + 24 * n])
    return [values[i:i + 3] for i in range(0, 3 * n, 3)]


def check_script_output(out, demcal, work):
    expect(out, "study 1 'py-example' (tensile): 2 points, 2 done", "the study line")
    expect(out, "1 swept", "max_strain is the swept parameter")

    # The table: every point's row holds each result as demcal stored it, to 6 digits.
    rows = json.loads(run([demcal, "results", "1", "--format", "json"], work))
    lines = {line.split()[0]: line.split() for line in out.splitlines() if line.split()}
    for row in rows:
        tokens = lines.get(str(row["point"]))
        if tokens is None:
            fail(f"no table row for point {row['point']}:\n{out}")
        for name in ("max_strain", "youngs_modulus", "tensile_strength", "yield_stress",
                     "elongation_at_break", "broken_rods"):
            if g6(row[name]) not in tokens:
                fail(f"point {row['point']}: {name} = {g6(row[name])} (demcal results) is not in its row {tokens}")
        if not 1e9 < row["youngs_modulus"] < 1e12:
            fail(f"implausible youngs_modulus {row['youngs_modulus']} Pa")
    for header in ("youngs_modulus [Pa]", "tensile_strength [Pa]", "elongation_at_break"):
        expect(out, header, "the table's header names result columns with their units")
    expect(out, "demcal results --format csv: 2 rows", "the csv path")
    expect(out, "results identical to the SQLite file's", "csv and SQLite agree to the last bit")
    expect(out, "particle_radius [m]", "the csv header gives parameter units")

    # The series of point 1, against demcal's own reader of the HDF5 file.
    expect(out, "point 1: " + os.path.join(work, "demcal.db.results", "study-1", "point-1.h5"), "the series file")
    exported = list(csv.reader(io.StringIO(run([demcal, "export", "1", "--series", "stress_strain", "--format", "csv"], work))))
    header, body = exported[0], exported[1:]
    expect(out, f"series stress_strain: {len(body)} samples", "the series length")
    for i, column in enumerate(header):
        values = [float(r[i]) for r in body]
        expect(out, f"  {column}: {g6(min(values))} .. {g6(max(values))}", f"series column {column}")

    # The last snapshot frame, against the VTK files demcal exports from the same frames.
    vtk_dir = os.path.join(work, "vtk")
    run([demcal, "export", "1", "--vtk", vtk_dir], work)
    last = sorted(f for f in os.listdir(vtk_dir) if f.startswith("particles_"))[-1]
    points = vtk_points(os.path.join(vtk_dir, last))
    expect(out, f"{len(points)} particles", "the frame's particle count")
    for axis, name in enumerate(("x [m]", "y [m]", "z [m]")):
        values = [p[axis] for p in points]
        expect(out, f"  {name}: {g6(min(values))} .. {g6(max(values))}", f"the last frame's {name} positions")
    expect(out, "particles with a broken rod: ", "the broken rods of the frame")


def shape(text):
    """Text lines with every number as '#', runs of blanks as one, and no results-folder path."""
    text = re.sub(r"\S*/demcal\.db\.results/", "demcal.db.results/", text)
    text = re.sub(r"-?\d+(\.\d+)?(e[+-]?\d+)?", "#", text)
    return [" ".join(line.split()) for line in text.splitlines() if line.strip()]


def check_doc(doc_path, script_text, output, demcal, script, work):
    doc = open(doc_path).read()
    blocks = re.findall(r"^```(\w*)\n(.*?)^```", doc, flags=re.S | re.M)
    if not blocks:
        fail(f"no code blocks in {doc_path}")
    commands = 0
    env = dict(os.environ, PATH=os.path.dirname(os.path.abspath(demcal)) + os.pathsep + os.environ.get("PATH", ""))
    for language, body in blocks:
        if language == "python":
            if body not in script_text:
                fail(f"this ```python block of {doc_path} is not in {SCRIPT} as written:\n{body}")
        elif language == "sh":
            for line in body.splitlines():
                words = shlex.split(line, comments=True)
                if words[:2] != ["python3", SCRIPT]:
                    continue
                # The doc's line as written, with Debian's python3 and the script's full path.
                out = run([PYTHON, script] + words[2:], work, env)
                if "study 1 'py-example'" not in out:
                    fail(f"`{line}` printed:\n{out}")
                commands += 1
        elif language == "text":
            # A sample of the script's output: the same lines as this run's, numbers and the
            # results folder's path aside (they change with the solver and the machine).
            if shape(body) != shape(output):
                fail(f"the ```text block of {doc_path} is not what the script prints now:\n"
                     f"--- doc\n{body}--- script\n{output}")
        else:
            fail(f"a ```{language} block in {doc_path}: only python, sh and text blocks are checked")
    if commands == 0:
        fail(f"no `python3 {SCRIPT}` line in the ```sh blocks of {doc_path}")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--demcal", required=True)
    parser.add_argument("--source", required=True, help="the repository root")
    args = parser.parse_args()
    demcal = os.path.abspath(args.demcal)
    script = os.path.join(os.path.abspath(args.source), SCRIPT)
    doc = os.path.join(os.path.abspath(args.source), "docs", "python.md")

    work = tempfile.mkdtemp(prefix="demcal_read_study_test_")
    with open(os.path.join(work, "study.json"), "w") as f:
        json.dump(STUDY, f)
    run([demcal, "submit", "study.json"], work)  # ./demcal.db, as in docs/python.md
    run([demcal, "run", "--jobs", "2"], work)

    out = run([PYTHON, script, "demcal.db", "--demcal", demcal], work)
    check_script_output(out, demcal, work)
    check_doc(doc, open(script).read(), out, demcal, script, work)
    shutil.rmtree(work)
    print(out, end="")
    print("read_study_test: ok")


if __name__ == "__main__":
    main()
