#!/usr/bin/env python3
"""Mutation fuzzing of the `vkhair` binary as a user runs it, on files it has never seen.

Every reader's seeds (fuzz/seeds/<format>/ and tests/fixtures/usd/) are mutated -- byte flips,
interesting values (0, 0xff, 0x7f, 0x80, 2^31, 2^63 as u32/u64), inserts, deletes, truncation,
chunk duplication, 1 to 3 of them stacked; a `.usdz` package's first entry is mutated inside a
rebuilt package half the time -- and each mutant goes through `vkhair info`, and a
share of them through `vkhair prep` and a 64x64 `vkhair render` (grooms as --hair, meshes as
--head). A run fails on any of:
  a signal (an abort, a segfault), a panic (exit 101 or "panicked" on stderr), an exit status
  other than 0 or 1, more than 2 lines on stderr, more than --timeout seconds, or a peak
  resident set above --max-rss-mib (the command's and its children's, from wait4).
Failing inputs are kept in fuzz/artifacts/mutate/<format>/ with the command and its stderr;
once fixed, copy them to fuzz/regressions/<format>/ (replayed by the tests).

  python3 fuzz/mutate.py --bin target/release/vkhair --per-format 4000   # the long run
  python3 fuzz/mutate.py --bin target/debug/vkhair --per-format 40       # the CI smoke

One line per format and a total are printed; exit status 1 when anything failed.
"""

import argparse
import concurrent.futures
import io
import os
import random
import shutil
import struct
import subprocess
import sys
import tempfile
import threading
import time
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
GROOM_FORMATS = ["hair", "tfx", "usc_data", "usda", "usdc", "usdz"]
FORMATS = GROOM_FORMATS + ["obj"]
EXTENSION = {"usc_data": "data"}
INTERESTING = [b"\x00", b"\xff", b"\x7f", b"\x80", struct.pack("<I", 2**31),
               struct.pack("<I", 2**32 - 1), struct.pack("<Q", 2**63), struct.pack("<Q", 2**64 - 1),
               struct.pack("<f", float("nan")), struct.pack("<f", float("inf"))]


def seeds(fmt):
    files = sorted((ROOT / "fuzz/seeds" / fmt).glob("*"))
    if fmt in ("usda", "usdc", "usdz"):
        files += sorted((ROOT / "tests/fixtures/usd").glob("*." + fmt))
    return [p.read_bytes() for p in files if p.is_file()]


def mutate(data, rng):
    data = bytearray(data)
    for _ in range(rng.randint(1, 3)):
        kind = rng.randrange(6)
        n = len(data)
        if n == 0:
            data += bytes(rng.randrange(256) for _ in range(rng.randint(1, 16)))
            continue
        at = rng.randrange(n)
        if kind == 0:  # one byte set
            data[at] = rng.randrange(256)
        elif kind == 1:  # an interesting value over the bytes there
            v = rng.choice(INTERESTING)
            data[at:at + len(v)] = v
        elif kind == 2:  # insert
            data[at:at] = bytes(rng.randrange(256) for _ in range(rng.randint(1, 16)))
        elif kind == 3:  # delete a range
            del data[at:at + rng.randint(1, max(1, n // 8))]
        elif kind == 4:  # truncate
            del data[at:]
        else:  # duplicate a chunk elsewhere
            chunk = data[at:at + rng.randint(1, max(1, n // 4))]
            to = rng.randrange(len(data) + 1)
            data[to:to] = chunk
    return bytes(data)


def mutate_package(data, rng):
    """A `.usdz` mutant: half the time its first entry is mutated and the package rebuilt (stored,
    CRCs right), so the mutation reaches the USD reader rather than stopping at the zip's CRC."""
    if rng.random() < 0.5:
        return mutate(data, rng)
    try:
        with zipfile.ZipFile(io.BytesIO(data)) as z:
            entries = [(i, z.read(i)) for i in z.infolist()]
    except (zipfile.BadZipFile, OSError, ValueError):
        return mutate(data, rng)
    out = io.BytesIO()
    with zipfile.ZipFile(out, "w", zipfile.ZIP_STORED) as z:
        for k, (info, body) in enumerate(entries):
            z.writestr(info.filename, mutate(body, rng) if k == 0 else body)
    return out.getvalue()


def commands(fmt, path, work, index):
    """The commands a mutant goes through: `info` always, `prep` and `render` for a share."""
    render = ["render", "--width", "64", "--height", "64", "--msaa", "1",
              "--out", str(work / "frame.png")]
    if fmt == "obj":
        groom = str(ROOT / "fuzz/seeds/hair/uniform.hair")
        cmds = [["prep", groom, "--guides", "3", "--growth-mesh", str(path), "--out",
                 str(work / "prep")]]
        if index % 10 == 0:
            cmds.append(render + ["--head", str(path)])
        return cmds
    cmds = [["info", str(path)]]
    if index % 8 == 0:
        cmds.append(["prep", str(path), "--guides", "3", "--out", str(work / "prep")])
    if index % 16 == 0:
        cmds.append(render + ["--hair", str(path), "--technique", "lines"])
    return cmds


def run(binary, args, timeout):
    """(exit status or -signal, stderr, seconds, peak RSS in KiB, timed out)."""
    started = time.monotonic()
    err = tempfile.TemporaryFile()
    proc = subprocess.Popen([binary] + args, stdout=subprocess.DEVNULL, stderr=err,
                            env=dict(os.environ, RUST_BACKTRACE="0"))
    timed_out = False

    def kill():
        nonlocal timed_out
        timed_out = True
        proc.kill()

    timer = threading.Timer(timeout, kill)
    timer.start()
    _, status, usage = os.wait4(proc.pid, 0)
    timer.cancel()
    proc.returncode = os.waitstatus_to_exitcode(status)
    seconds = time.monotonic() - started
    err.seek(0)
    text = err.read().decode("utf-8", "replace")
    return proc.returncode, text, seconds, usage.ru_maxrss, timed_out


def problem(rc, stderr, seconds, rss_kib, timed_out, limits):
    if timed_out:
        return f"no answer within {limits.timeout} s"
    if rc < 0:
        return f"signal {-rc}"
    if rc == 101 or "panicked" in stderr:
        return "panic"
    if rc not in (0, 1):
        return f"exit status {rc}"
    lines = [l for l in stderr.splitlines() if l.strip()]
    if len(lines) > 2:
        return f"{len(lines)} lines on stderr"
    if rss_kib > limits.max_rss_mib * 1024:
        return f"peak RSS {rss_kib // 1024} MiB"
    return None


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--bin", default=str(ROOT / "target/release/vkhair"))
    ap.add_argument("--per-format", type=int, default=200, help="mutants per format")
    ap.add_argument("--formats", default=",".join(FORMATS))
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 2)
    ap.add_argument("--timeout", type=float, default=20.0, help="seconds per command")
    ap.add_argument("--max-rss-mib", type=int, default=1024)
    ap.add_argument("--artifacts", default=str(ROOT / "fuzz/artifacts/mutate"))
    limits = ap.parse_args()
    binary = os.path.abspath(limits.bin)
    if not os.access(binary, os.X_OK):
        sys.exit(f"{binary}: not built (cargo build --release)")
    formats = limits.formats.split(",")
    status = 0
    total = {"files": 0, "runs": 0, "failed": 0, "worst_rss": 0, "worst_s": 0.0}
    with tempfile.TemporaryDirectory(prefix="vkhair-mutate-") as tmp:
        tmp = Path(tmp)
        for fmt in formats:
            pool = seeds(fmt)
            if not pool:
                sys.exit(f"no seeds for {fmt}")
            rng = random.Random(f"{limits.seed}-{fmt}")
            mutator = mutate_package if fmt == "usdz" else mutate
            mutants = [mutator(rng.choice(pool), rng) for _ in range(limits.per_format)]
            tally = {"runs": 0, "failed": 0, "worst_rss": 0, "worst_s": 0.0, "kinds": {}}
            lock = threading.Lock()

            def one(i):
                work = tmp / f"{fmt}-{i}"
                work.mkdir()
                path = work / f"mutant.{EXTENSION.get(fmt, fmt)}"
                path.write_bytes(mutants[i])
                for args in commands(fmt, path, work, i):
                    rc, stderr, secs, rss, timed_out = run(binary, args, limits.timeout)
                    why = problem(rc, stderr, secs, rss, timed_out, limits)
                    with lock:
                        tally["runs"] += 1
                        tally["worst_rss"] = max(tally["worst_rss"], rss)
                        tally["worst_s"] = max(tally["worst_s"], secs)
                        if why:
                            tally["failed"] += 1
                            kind = why.split(" ")[0]
                            tally["kinds"][kind] = tally["kinds"].get(kind, 0) + 1
                            keep = Path(limits.artifacts) / fmt
                            keep.mkdir(parents=True, exist_ok=True)
                            name = f"{limits.seed}-{i}.{EXTENSION.get(fmt, fmt)}"
                            (keep / name).write_bytes(mutants[i])
                            (keep / (name + ".txt")).write_text(
                                f"vkhair {' '.join(args)}\n{why}\n{stderr}")
                shutil.rmtree(work, ignore_errors=True)

            with concurrent.futures.ThreadPoolExecutor(limits.jobs) as ex:
                list(ex.map(one, range(len(mutants))))
            kinds = ", ".join(f"{k} {n}" for k, n in sorted(tally["kinds"].items()))
            print(f"mutate {fmt}: {len(mutants)} files, {tally['runs']} runs, "
                  f"{tally['failed']} failed{' (' + kinds + ')' if kinds else ''}, "
                  f"peak RSS {tally['worst_rss'] // 1024} MiB, slowest {tally['worst_s']:.1f} s",
                  flush=True)
            total["files"] += len(mutants)
            for k in ("runs", "failed"):
                total[k] += tally[k]
            total["worst_rss"] = max(total["worst_rss"], tally["worst_rss"])
            total["worst_s"] = max(total["worst_s"], tally["worst_s"])
            if tally["failed"]:
                status = 1
    print(f"mutate total: {total['files']} files, {total['runs']} runs, {total['failed']} failed, "
          f"peak RSS {total['worst_rss'] // 1024} MiB, slowest {total['worst_s']:.1f} s")
    if status:
        print(f"failing inputs: {limits.artifacts}", file=sys.stderr)
    return status


if __name__ == "__main__":
    sys.exit(main())
