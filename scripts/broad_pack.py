#!/usr/bin/env python3
"""Packs the eight BROAD development trials into data/broad/*.cols.gz (format: data/broad/README.md).

From the dataset's own files (the BROAD repository's data_hdf5/, needs Debian's python3-h5py):
    scripts/broad_pack.py --from-hdf5 PATH/TO/broad/data_hdf5 --out data/broad
From a folder of the trials as CSV (e.g. made by --unpack, or converted by another tool with the
same columns and decimals):
    scripts/broad_pack.py --from-csv PATH/TO/csv --out data/broad
Back to the CSV, e.g. for another tool:
    scripts/broad_pack.py --unpack data/broad/10_undisturbed_slow_translation_A.cols.gz > trial10.csv

Every pack is unpacked again and compared with its CSV text, character for character; the
script stops with an error if they differ. The output is deterministic (gzip with no name and
no time stamp), so re-running it on the same input gives the same bytes as committed.

Only these eight trials: the others of the dataset are the ones the project is judged on and
must not be tuned on (data/broad/README.md).
"""
import argparse
import gzip
import math
import os
import sys

TRIALS = [
    "03_undisturbed_slow_rotation_C",
    "07_undisturbed_fast_rotation_B",
    "09_undisturbed_fast_rotation_with_breaks_B",
    "10_undisturbed_slow_translation_A",
    "12_undisturbed_slow_translation_C",
    "15_undisturbed_fast_translation_A",
    "25_disturbed_tapping_B",
    "27_disturbed_phone_vibration_B",
]
# Column, decimals (the CSV's fixed precision; the data carry less: see data/broad/README.md).
COLUMNS = [("t_s", 6), ("ax_g", 6), ("ay_g", 6), ("az_g", 6), ("gx_dps", 5), ("gy_dps", 5), ("gz_dps", 5),
           ("qw", 7), ("qx", 7), ("qy", 7), ("qz", 7), ("moving", 0)]
MAGIC = "emu-broad-columns 1"
G_M_S2 = 9.80665  # standard gravity: m/s^2 per g


def csv_from_hdf5(path):
    """The CSV text of one BROAD .hdf5: SI units to g and deg/s, time from sampling_rate."""
    import h5py  # Debian: python3-h5py
    with h5py.File(path, "r") as f:
        acc, gyr, quat, mov = f["imu_acc"][()], f["imu_gyr"][()], f["opt_quat"][()], f["movement"][()]
        rate = float(f.attrs["sampling_rate"])
    lines = [",".join(c for c, _ in COLUMNS)]
    for k in range(len(acc)):
        cells = ["%.6f" % (k / rate)]
        cells += ["%.6f" % (float(v) / G_M_S2) for v in acc[k]]
        cells += ["%.5f" % math.degrees(float(v)) for v in gyr[k]]
        cells += ["nan" if math.isnan(float(v)) else "%.7f" % float(v) for v in quat[k]]
        cells.append("1" if mov[k] else "0")
        lines.append(",".join(cells))
    return "\n".join(lines) + "\n"


def to_int(cell, decimals, where):
    """'-0.012300' with 6 decimals -> -12300; checks the cell has exactly that many decimals."""
    neg = cell.startswith("-")
    whole, dot, frac = cell.lstrip("-").partition(".")
    if len(frac) != decimals or (decimals > 0) != bool(dot) or not (whole + frac).isdigit():
        sys.exit(f"{where}: '{cell}' does not have exactly {decimals} decimals")
    v = int(whole + frac)
    return -v if neg else v


def pack(csv_text, name):
    lines = csv_text.rstrip("\n").split("\n")
    header = lines[0].split(",")
    if header != [c for c, _ in COLUMNS]:
        sys.exit(f"{name}: header {header}, expected {[c for c, _ in COLUMNS]}")
    rows = [l.split(",") for l in lines[1:]]
    out = [MAGIC,
           f"# BROAD trial {name}: Laidig, Caruso, Cereatti, Seel, Data 6(7) 2021, CC BY 4.0 (data/broad/README.md)",
           f"rows {len(rows)}"]
    for i, (col, dec) in enumerate(COLUMNS):
        out.append(f"column {col} {dec}")
        prev = 0
        for k, r in enumerate(rows):
            cell = r[i]
            if cell == "nan":
                out.append("nan")
                continue
            v = to_int(cell, dec, f"{name}: row {k + 1}, {col}")
            if v == 0 and cell.startswith("-"):
                out.append("-0")
            else:
                out.append(str(v - prev))
            prev = v
    out.append("end")
    return ("\n".join(out) + "\n").encode()


def unpack(text):
    """The CSV text of a .cols.gz's text (the inverse of pack)."""
    lines = text.split("\n")
    if lines[0] != MAGIC:
        sys.exit(f"expected '{MAGIC}' on the first line")
    i = 1
    while lines[i].startswith("#"):
        i += 1
    n = int(lines[i].split()[1])
    i += 1
    names, cols = [], []
    while lines[i] != "end":
        _, col, dec = lines[i].split()
        dec = int(dec)
        i += 1
        prev, vals = 0, []
        for tok in lines[i:i + n]:
            if tok == "nan":
                vals.append("nan")
                continue
            if tok == "-0":
                prev = 0
                s = "0" * (dec + 1)
                vals.append("-" + (s[:-dec] + "." + s[-dec:] if dec else s))
                continue
            prev += int(tok)
            s = str(abs(prev)).rjust(dec + 1, "0")
            vals.append(("-" if prev < 0 else "") + (s[:-dec] + "." + s[-dec:] if dec else s))
        i += n
        names.append(col)
        cols.append(vals)
    return "\n".join([",".join(names)] + [",".join(r) for r in zip(*cols)]) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    src = ap.add_mutually_exclusive_group(required=True)
    src.add_argument("--from-hdf5", metavar="DIR", help="the BROAD repository's data_hdf5/ folder")
    src.add_argument("--from-csv", metavar="DIR", help="a folder with the eight trials as CSV")
    src.add_argument("--unpack", metavar="FILE", help="print the CSV of a .cols.gz")
    ap.add_argument("--out", metavar="DIR", default="data/broad", help="where to write the .cols.gz (default data/broad)")
    ap.add_argument("--compare-csv", metavar="DIR", help="with --from-hdf5: also require the CSVs in DIR to be identical")
    a = ap.parse_args()
    if a.unpack:
        with gzip.open(a.unpack, "rt") as f:
            sys.stdout.write(unpack(f.read()))
        return
    os.makedirs(a.out, exist_ok=True)
    for name in TRIALS:
        if a.from_hdf5:
            text = csv_from_hdf5(os.path.join(a.from_hdf5, name + ".hdf5"))
            if a.compare_csv:
                with open(os.path.join(a.compare_csv, name + ".csv")) as f:
                    if f.read() != text:
                        sys.exit(f"{name}: the CSV converted from the HDF5 differs from {a.compare_csv}")
        else:
            with open(os.path.join(a.from_csv, name + ".csv")) as f:
                text = f.read()
        packed = pack(text, name)
        if unpack(packed.decode()) != text:
            sys.exit(f"{name}: unpacking does not give the CSV back (a bug in this script)")
        dst = os.path.join(a.out, name + ".cols.gz")
        with open(dst, "wb") as f:
            f.write(gzip.compress(packed, compresslevel=9, mtime=0))
        print(f"{dst}: {len(text.splitlines()) - 1} rows, {len(text)} -> {os.path.getsize(dst)} bytes", file=sys.stderr)


if __name__ == "__main__":
    main()
