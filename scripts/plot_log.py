#!/usr/bin/env python3
"""Plot pointingd telemetry logs (.ptlm) to PNG.

    scripts/plot_log.py FILE... [--out DIR] [--check]

Reads the files directly with a small reader written from the format spec in
daemon/telemetry/README.md ("On-disk format") -- it shares no code with the C++ reader, so it also
checks that the spec is enough to read a log. Field positions come from each file's own header
tables, so logs from newer daemons (more fields) plot too. Corrupt regions are skipped with a
warning naming the file and byte offset, like `pointingctl log export`.

Writes pointing_error.png, attitude.png, targets_vs_estimates.png, servo_commands.png and
loop_timing.png into DIR (default: plots/). --check exits non-zero unless all five were written
with data. Exits 77 if matplotlib is missing (CTest treats that as "skipped").
"""
import argparse
import os
import struct
import sys
import zlib

FILE_MAGIC = b"PTLM\r\n\x1a\n"
FRAME_MARKER = b"\xa5\x5a"
FRAME_OVERHEAD = 14
MAX_PAYLOAD = 4096
SYNC_KIND = 0xFF
# type code -> (struct format char, size)
TYPES = {1: ("b", 1), 2: ("B", 1), 3: ("h", 2), 4: ("H", 2), 5: ("i", 4), 6: ("I", 4),
         7: ("q", 8), 8: ("Q", 8), 9: ("f", 4), 10: ("d", 8), 11: ("B", 1), 12: ("s", 1)}


def warn(path, offset, msg):
    print(f"warning: {path}: offset {offset}: {msg}", file=sys.stderr)


def parse_header(data, path):
    """Returns (kinds, header_size): kinds maps kind id -> (name, [(field, type, count, offset)])."""
    if len(data) < 12 or data[:8] != FILE_MAGIC:
        warn(path, 0, "no telemetry file magic")
        return None, 0
    (size,) = struct.unpack_from("<I", data, 12)
    if size > len(data) or size < 80:
        warn(path, 0, "header torn or malformed")
        return None, 0
    (crc,) = struct.unpack_from("<I", data, size - 4)
    if zlib.crc32(data[:size - 4]) != crc:
        warn(path, 0, "header CRC mismatch")
        return None, 0
    pos = 8 + 2 + 2 + 4 + 4 + 4 + 8 + 8 + 1 + 36
    kinds = {}
    (nkinds,) = struct.unpack_from("<B", data, pos)
    pos += 1

    def string(p):
        n = data[p]
        return data[p + 1:p + 1 + n].decode("utf-8", "replace"), p + 1 + n

    for _ in range(nkinds):
        kind, _record_size = struct.unpack_from("<BH", data, pos)
        name, pos = string(pos + 3)
        (nfields,) = struct.unpack_from("<H", data, pos)
        pos += 2
        fields = []
        for _ in range(nfields):
            fname, pos = string(pos)
            ftype, count, offset = struct.unpack_from("<BHH", data, pos)
            _unit, pos = string(pos + 5)
            fields.append((fname, ftype, count, offset))
        kinds[kind] = (name, fields)
    return kinds, size


def read_records(path):
    """Yields (kind_name, {field: value}) for every intact record of one file."""
    with open(path, "rb") as f:
        data = f.read()
    kinds, pos = parse_header(data, path)
    if kinds is None:
        return
    bad = None
    n = len(data)
    while pos < n:
        if data[pos:pos + 2] == FRAME_MARKER and pos + FRAME_OVERHEAD <= n:
            length, kind, _res, _seq = struct.unpack_from("<HBBI", data, pos + 2)
            end = pos + FRAME_OVERHEAD + length
            if length <= MAX_PAYLOAD and end <= n:
                (crc,) = struct.unpack_from("<I", data, end - 4)
                if zlib.crc32(data[pos + 2:end - 4]) == crc:
                    if bad is not None:
                        warn(path, bad, f"corrupt region of {pos - bad} bytes skipped")
                        bad = None
                    if kind != SYNC_KIND and kind in kinds:
                        name, fields = kinds[kind]
                        payload = data[pos + 10:end - 4]
                        rec = {}
                        for fname, ftype, count, offset in fields:
                            fmt, size = TYPES.get(ftype, (None, 0))
                            if fmt is None or offset + size * count > len(payload):
                                continue
                            if ftype == 12:
                                rec[fname] = payload[offset:offset + count].split(b"\0")[0].decode("utf-8", "replace")
                            else:
                                vals = struct.unpack_from(f"<{count}{fmt}", payload, offset)
                                rec[fname] = vals[0] if count == 1 else list(vals)
                        yield name, rec
                    pos = end
                    continue
        if bad is None:
            bad = pos
        pos += 1
    if bad is not None:
        warn(path, bad, f"torn or corrupt tail, {n - bad} bytes skipped")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("files", nargs="+")
    ap.add_argument("--out", default="plots")
    ap.add_argument("--check", action="store_true", help="fail unless every plot had data")
    args = ap.parse_args()
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("plot_log.py: matplotlib not available (apt install python3-matplotlib); skipping", file=sys.stderr)
        return 77

    ticks = []
    for path in args.files:
        ticks.extend(rec for kind, rec in read_records(path) if kind == "tick")
    if not ticks:
        print("plot_log.py: no tick records in the given files", file=sys.stderr)
        return 1
    t0 = ticks[0]["t_mono_ns"]
    t = [(r["t_mono_ns"] - t0) * 1e-9 for r in ticks]

    def col(name):
        return [r.get(name, float("nan")) for r in ticks]

    os.makedirs(args.out, exist_ok=True)
    # file -> (title, [panel: (y label, [(field, legend label)])])
    plots = {
        "pointing_error.png": ("Pointing error (target - estimate)", [
            ("deg", [("err_az_deg", "azimuth"), ("err_el_deg", "elevation"), ("err_total_deg", "total")])]),
        "attitude.png": ("Attitude estimate", [
            ("azimuth [deg]", [("att_az_deg", "azimuth"), ("att_az_sigma_deg", "1-sigma")]),
            ("elevation / tilt [deg]", [("att_el_deg", "elevation"), ("att_tilt_deg", "tilt"),
                                        ("att_el_sigma_deg", "el 1-sigma")])]),
        "targets_vs_estimates.png": ("Target vs estimate", [
            ("azimuth [deg]", [("target_az_deg", "target"), ("att_az_deg", "estimate")]),
            ("elevation [deg]", [("target_el_deg", "target"), ("att_el_deg", "estimate")])]),
        "servo_commands.png": ("Servo commands and joint angles", [
            ("az rate [deg/s]", [("az_cmd_rate_dps", "az rate command")]),
            ("angle [deg]", [("az_cmd_deg", "az command"), ("az_joint_deg", "az joint"),
                             ("el_cmd_deg", "el command"), ("el_joint_deg", "el joint")])]),
    }
    written = []
    for fname, (title, panels) in plots.items():
        fig, axes = plt.subplots(len(panels), 1, figsize=(10, 3 + 2 * len(panels)), sharex=True, squeeze=False)
        for ax, (unit, series) in zip(axes[:, 0], panels):
            for field, label in series:
                ax.plot(t, col(field), label=label, linewidth=0.8)
            ax.set_ylabel(unit)
            ax.grid(True, alpha=0.3)
            ax.legend(loc="upper right")
        axes[0, 0].set_title(title)
        axes[-1, 0].set_xlabel("time since first tick [s]")
        fig.tight_layout()
        fig.savefig(os.path.join(args.out, fname), dpi=100)
        plt.close(fig)
        written.append(fname)

    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(10, 6), sharex=True)
    for field, label in (("period_ns", "period"), ("compute_ns", "compute"), ("latency_ns", "latency")):
        ax1.plot(t, [v * 1e-6 for v in col(field)], label=label, linewidth=0.8)
    ax1.set_ylabel("ms")
    ax1.set_title("Loop timing")
    ax1.grid(True, alpha=0.3)
    ax1.legend(loc="upper right")
    ax2.step(t, col("overruns"), where="post")
    ax2.set_ylabel("overruns (cumulative)")
    ax2.set_xlabel("time since first tick [s]")
    ax2.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(args.out, "loop_timing.png"), dpi=100)
    plt.close(fig)
    written.append("loop_timing.png")

    print(f"plot_log.py: {len(ticks)} ticks from {len(args.files)} file(s) -> {args.out}/ ({', '.join(written)})")
    if args.check:
        missing = [f for f in written if os.path.getsize(os.path.join(args.out, f)) < 1000]
        if missing or len(ticks) < 10:
            print(f"plot_log.py: check failed: {missing or 'too few ticks'}", file=sys.stderr)
            return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
