#!/usr/bin/python3
"""Read a demcal study into pandas, and one of its points' series and snapshots with h5py.

    python3 examples/python/read_study.py demcal.db                     # the newest study, its first done point
    python3 examples/python/read_study.py demcal.db --study 1 --point 2
    python3 examples/python/read_study.py demcal.db --demcal demcal     # also through `demcal results --format csv`

It reads the SQLite file and the HDF5 files directly (docs/schema.md has their layout), so it
needs no demcal binary unless --demcal is given. Debian 12: python3-pandas and python3-h5py
(scripts/install-deps.sh installs both). docs/python.md walks through it: every code block
there is a piece of this file (tests/examples/read_study_test.py checks that).
"""
import argparse
import contextlib
import io
import os
import pathlib
import sqlite3
import subprocess
import sys

import h5py
import pandas as pd


def connect(db_path):
    # Read-only (mode=ro): safe beside a running `demcal run`, which keeps writing in WAL mode.
    uri = pathlib.Path(db_path).absolute().as_uri() + "?mode=ro"
    return contextlib.closing(sqlite3.connect(uri, uri=True))


def read_results(db_path, study_id):
    """One row per point (index point_id): idx, state, every parameter, every result, in SI.

    Result columns carry their unit in the name ('youngs_modulus [Pa]', as `demcal results`
    writes them); parameters are in the SI unit their scenario declares.
    """
    study_id = int(study_id)  # the view's name is built from it
    with connect(db_path) as con:
        results = pd.read_sql_query(
            f"SELECT * FROM study_{study_id}_results ORDER BY idx", con, index_col="point_id")
        columns = pd.read_sql_query(
            "SELECT kind, name, unit FROM study_columns WHERE study_id = ?", con, params=(study_id,))
    units = {c.name: c.unit for c in columns.itertuples() if c.unit}  # results' units; parameters have none here
    results = results.rename(columns=lambda name: f"{name} [{units[name]}]" if name in units else name)
    parameters = [f"{n} [{units[n]}]" if n in units else n for n in columns["name"][columns["kind"] == "parameter"]]
    return results, parameters


def swept(results, parameters):
    """The parameters that differ between the points: what the study varied."""
    return [p for p in parameters if results[p].nunique(dropna=False) > 1]


def read_results_csv(demcal, db_path, study_id):
    """The same table from `demcal results ID --format csv`: every digit, parameter units too."""
    csv = subprocess.run([demcal, "results", str(study_id), "--format", "csv", "--db", db_path],
                         check=True, capture_output=True, text=True).stdout
    # round_trip: pandas' default parser may miss the last bit; this reads back the stored double.
    return pd.read_csv(io.StringIO(csv), index_col="point", float_precision="round_trip")


def series_file(db_path, point_id):
    """The point's HDF5 file (points.series_path, stored relative to the database's folder)."""
    with connect(db_path) as con:
        row = con.execute("SELECT series_path FROM points WHERE id = ?", (int(point_id),)).fetchone()
    if row is None or row[0] is None:
        return None
    return os.path.join(os.path.dirname(os.path.abspath(db_path)), row[0])


def unit_of(dataset):
    unit = dataset.attrs.get("unit", b"")
    return unit.decode() if isinstance(unit, bytes) else str(unit)


def read_series(h5_path):
    """Every series of a point: {name: DataFrame}, one column per dataset, the abscissa first."""
    series = {}
    with h5py.File(h5_path, "r") as f:
        for name, group in f.items():  # in the order written (link creation order is tracked)
            if name == "snapshots":  # particle frames, not a series (read_frame below)
                continue
            columns = {}
            for column, data in group.items():  # one 1-D dataset per column, equal lengths
                unit = unit_of(data)
                columns[f"{column} [{unit}]" if unit else column] = data[()]
            series[name] = pd.DataFrame(columns)
    return series


def read_frame(h5_path, k=-1):
    """Snapshot frame k (default the last) of a point: (time [s], particles as a DataFrame), or None."""
    with h5py.File(h5_path, "r") as f:
        if "snapshots" not in f:
            return None
        snapshots = f["snapshots"]
        k = range(int(snapshots.attrs["frames"]))[k]
        frame = snapshots[f"frame_{k:06d}"]
        position = frame["position"][()]  # float64 [N, 3], m
        particles = pd.DataFrame({
            "x [m]": position[:, 0], "y [m]": position[:, 1], "z [m]": position[:, 2],
            "radius [m]": snapshots["radius"][()],
            "temperature [K]": frame["temperature"][()],
            "broken_rods": frame["broken_rods"][()]})
        return float(snapshots["time"][k]), particles


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("db", help="the study database (demcal.db)")
    parser.add_argument("--study", type=int, help="study id (default: the newest)")
    parser.add_argument("--point", type=int, help="point whose series to read (default: its first done point)")
    parser.add_argument("--demcal", help="a demcal binary: also read the table through `demcal results --format csv`")
    args = parser.parse_args()
    if not os.path.exists(args.db):
        sys.exit(f"read_study: no database at {args.db}")

    with connect(args.db) as con:
        study = con.execute("SELECT id, name, scenario FROM studies WHERE id = coalesce(?, (SELECT max(id) FROM studies))",
                            (args.study,)).fetchone()
    if study is None:
        sys.exit(f"read_study: no study {args.study or ''} in {args.db}")
    study_id, name, scenario = study

    results, parameters = read_results(args.db, study_id)
    outputs = [c for c in results.columns if c not in parameters and c not in ("idx", "state")]
    states = results.state.value_counts()
    print(f"study {study_id} '{name}' ({scenario}): {len(results)} points, "
          + ", ".join(f"{n} {s}" for s, n in states.items()))
    varied = swept(results, parameters)
    print(f"{len(parameters)} parameters, {len(varied)} swept; results: {', '.join(outputs)}")
    with pd.option_context("display.width", 200):
        print(results[["state"] + varied + outputs].to_string(float_format="{:.6g}".format))

    if args.demcal:
        csv = read_results_csv(args.demcal, args.db, study_id)
        same = all((csv[c].astype(float) - results[c].astype(float)).abs().max() == 0 for c in outputs)
        print(f"demcal results --format csv: {len(csv)} rows, {len(csv.columns)} columns, "
              f"results {'identical to' if same else 'DIFFERENT from'} the SQLite file's")
        print(f"  and the parameters' units: {', '.join(c for c in csv.columns if '[' in c and c not in outputs)}")

    if args.point is not None and args.point not in results.index:
        sys.exit(f"read_study: point {args.point} is not in study {study_id}")
    point = args.point or next(iter(results.index[results.state == "done"]), None)
    path = series_file(args.db, point) if point is not None else None
    if path is None:
        print("no point with a series file yet")
        return
    print(f"point {point}: {path}")
    for series_name, table in read_series(path).items():
        print(f"series {series_name}: {len(table)} samples")
        for column in table.columns:
            print(f"  {column}: {table[column].min():.6g} .. {table[column].max():.6g}")

    snapshot = read_frame(path)
    if snapshot is None:
        print("no snapshots (add \"snapshots\": {\"frames\": 10} to the study file)")
        return
    time, particles = snapshot
    print(f"last snapshot frame at t = {time:.6g} s: {len(particles)} particles")
    for column in ("x [m]", "y [m]", "z [m]", "temperature [K]"):
        print(f"  {column}: {particles[column].min():.6g} .. {particles[column].max():.6g}")
    print(f"  particles with a broken rod: {(particles.broken_rods > 0).sum()}")


if __name__ == "__main__":
    main()
