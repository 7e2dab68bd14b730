#!/usr/bin/env python3
"""Soak: one atlas store under everything its users run at once.

For --minutes (10 on the bench, 2 in the test suite), in rounds:
  * `cranio ingest` of a generated 40-study archive with 2 workers, killed
    with SIGKILL at a random moment and then resumed to its end;
  * `cranio compare --atlas` of one patient against the same store, in a loop;
  * `cranio atlas report` of the store, in a loop.
Each round writes a new archive (its own seed: other studies) into the same
store. At the end it checks that every study is in the atlas exactly once,
that every comparison saw one whole revision (its member count is the
revision's, and one revision number never came with two different files),
that `atlas check` passes with no orphan file, and that no file is left in
the spool or staged by an add. Prints the figures as JSON (and --summary
FILE); exits 1 when a check fails.

usage: bench/soak.py --cranio build/app/cranio --work DIR [--minutes 10]
"""
import argparse
import json
import random
import shutil
import sqlite3
import subprocess
import sys
import threading
import time
from pathlib import Path

# A small CT grid (96 x 96 x 36 voxels of 2.2 x 2.2 x 4.4 mm): ingest speed is
# the store's and the pipeline's, not the segmentation's on big volumes.
CONFIG = """[synth.ct]
columns = 96
rows = 96
slices = 36
spacing_mm = [2.2, 2.2, 4.4]

[ingest.selection]
max_slice_spacing_mm = 5.0
"""


class Soak:
    def __init__(self, args):
        self.cranio = str(Path(args.cranio).resolve())
        self.work = Path(args.work).resolve()
        self.studies = args.studies
        self.rng = random.Random(args.seed)
        self.store = self.work / "store"
        self.config = self.work / "soak.toml"
        self.stop = threading.Event()
        self.lock = threading.Lock()
        self.failures = []
        self.readers = []  # (bin, revision, members, sha256) of each comparison
        self.counts = {"comparisons": 0, "reports": 0, "restarts": 0, "rounds": 0, "studies": 0, "expected_added": 0}

    def run(self, *args, check=True, timeout=900):
        r = subprocess.run([self.cranio, "--config", str(self.config), *map(str, args)],
                           capture_output=True, text=True, timeout=timeout)
        if check and r.returncode != 0:
            raise RuntimeError(f"cranio {' '.join(map(str, args))}: exit {r.returncode}: {r.stderr.strip()}")
        return r

    def fail(self, what):
        with self.lock:
            self.failures.append(what)

    # The patient: the chosen series of a one-study archive of its own seed.
    def make_patient(self):
        self.run("phantom", "archive", "-o", self.work / "patient_archive", "--studies", 1, "--seed", 100000)
        study = json.loads((self.work / "patient_archive" / "truth.json").read_text())["studies"][0]
        series = self.work / "patient_archive" / study["folder"] / study["expected"]
        self.run("surface", series, "-o", self.work / "patient.ply")
        return study["bin"]

    # Runs `command(out)` until stopped, at a user's pace. Until the store
    # has what the reader needs (the first success), failing is expected;
    # after it, every failure is one. `landed(out)` takes a success's output.
    def reader_loop(self, name, command, landed):
        succeeded = False
        i = 0
        while not self.stop.is_set():
            i += 1
            out = self.work / "readers" / f"{name}_{i}"
            r = self.run(*command(out), check=False)
            if r.returncode == 0 and landed(out):
                succeeded = True
            elif succeeded:
                self.fail(f"{name} {i}: exit {r.returncode}: {r.stderr.strip()}")
            shutil.rmtree(out, ignore_errors=True)
            time.sleep(1.0)  # not a loop that starves the writers

    def compared(self, out):
        atlas = json.loads((out / "metrics.json").read_text())["atlas"]
        with self.lock:
            self.readers.append((atlas["bin"], atlas["revision"], atlas["members"], atlas["revision_sha256"]))
            self.counts["comparisons"] += 1
        return True

    def reported(self, out):
        if not any(out.glob("atlas_*.html")):
            return False  # no bin with members yet
        with self.lock:
            self.counts["reports"] += 1
        return True

    # One archive: ingested, killed at a random moment, resumed to its end.
    def ingest_round(self, n):
        archive = self.work / f"archive_{n}"
        self.run("phantom", "archive", "-o", archive, "--studies", self.studies, "--seed", n)
        truth = json.loads((archive / "truth.json").read_text())["studies"]
        command = [self.cranio, "--config", str(self.config), "ingest", str(archive), "--store", str(self.store),
                   "--workers", "2"]
        p = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        try:
            p.wait(timeout=self.rng.uniform(1.0, 12.0))
        except subprocess.TimeoutExpired:
            p.kill()  # SIGKILL
            p.wait()
            self.counts["restarts"] += 1
        r = subprocess.run(command, capture_output=True, text=True, timeout=900)
        if r.returncode not in (0, 5):  # 5: some studies failed, as the archive's broken ones do
            self.fail(f"round {n}: the resumed ingest exited {r.returncode}: {r.stderr.strip()}")
        self.counts["studies"] += len(truth)
        self.counts["expected_added"] += sum(1 for s in truth if s["outcome"] == "added")
        shutil.rmtree(archive, ignore_errors=True)

    def check_store(self):
        listing = self.work / "list.json"
        self.run("--json", listing, "atlas", "list", self.store)
        bins = json.loads(listing.read_text())["bins"]
        members = sum(b["members"] for b in bins)
        if members != self.counts["expected_added"]:
            self.fail(f"the atlas holds {members} members, the archives {self.counts['expected_added']} eligible studies")
        status = self.work / "status.json"
        self.run("--json", status, "ingest", "status", self.store, check=False)
        added = json.loads(status.read_text())["studies_by_state"].get("added", 0)
        if added != self.counts["expected_added"]:
            self.fail(f"the ledger has {added} studies added, the archives {self.counts['expected_added']}")
        db = sqlite3.connect(f"file:{self.store / 'catalog.sqlite'}?mode=ro", uri=True)
        rows, scans = db.execute("SELECT COUNT(*), COUNT(DISTINCT scan) FROM members").fetchone()
        current = dict(db.execute("SELECT name, mesh_sha256 FROM bins").fetchall())
        db.close()
        if rows != scans:
            self.fail(f"{rows - scans} scans are members more than once")
        check = self.work / "check.json"
        r = self.run("--json", check, "atlas", "check", self.store, check=False)
        report = json.loads(check.read_text())
        if r.returncode != 0 or report["orphan_files"] != 0:
            self.fail(f"atlas check: exit {r.returncode}, {report['orphan_files']} orphan files, {report['problems']}")
        left = [str(p.relative_to(self.store)) for p in self.store.rglob("*")
                if p.is_file() and (p.name.startswith(".incoming-") or "spool" in p.parts)]
        if left:
            self.fail(f"left in the spool or staged: {left[:5]}")
        final = {b["bin"]: b["revision"] for b in bins}
        return current, final

    def check_readers(self, current, final):
        by_revision = {}
        for bin_name, revision, members, sha in self.readers:
            if members != revision:
                self.fail(f"a comparison saw {members} members with revision {revision} of {bin_name}")
            if by_revision.setdefault((bin_name, revision), sha) != sha:
                self.fail(f"revision {revision} of {bin_name} came with two different files")
        for (bin_name, revision), sha in by_revision.items():
            if revision == final.get(bin_name) and sha != current.get(bin_name):
                self.fail(f"revision {revision} of {bin_name} as a comparison saw it is not the catalog's file")
        return len(by_revision)

    def check_overlap(self, figures):
        # A soak whose readers never ran beside the writers proves nothing.
        if figures["comparisons"] == 0 or figures["reports"] == 0 or figures["revisions_seen"] < 2:
            self.fail("the readers did not run beside the adds (no comparison, no report, or one revision seen)")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--cranio", required=True)
    ap.add_argument("--work", required=True, help="working folder (emptied first)")
    ap.add_argument("--minutes", type=float, default=10.0)
    ap.add_argument("--studies", type=int, default=40)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--summary", help="also write the figures to this JSON file")
    args = ap.parse_args()
    soak = Soak(args)
    shutil.rmtree(soak.work, ignore_errors=True)
    soak.work.mkdir(parents=True)
    soak.config.write_text(CONFIG)
    bin_name = soak.make_patient()
    t0 = time.monotonic()
    deadline = t0 + 60.0 * args.minutes
    compare = lambda out: ("compare", soak.work / "patient.ply", "--atlas", soak.store, "--bin", bin_name, "-o", out)
    report = lambda out: ("atlas", "report", soak.store, "-o", out)
    readers = [threading.Thread(target=soak.reader_loop, args=("compare", compare, soak.compared)),
               threading.Thread(target=soak.reader_loop, args=("report", report, soak.reported))]
    for t in readers:
        t.start()
    try:
        while soak.counts["rounds"] == 0 or time.monotonic() < deadline:
            soak.counts["rounds"] += 1
            soak.ingest_round(soak.counts["rounds"])
    finally:
        soak.stop.set()
        for t in readers:
            t.join()
    seconds = time.monotonic() - t0
    current, final = soak.check_store()
    revisions = soak.check_readers(current, final)
    figures = dict(soak.counts, seconds=round(seconds, 1), revisions_seen=revisions, bin=bin_name,
                   studies_per_minute=round(60.0 * soak.counts["studies"] / seconds, 1))
    soak.check_overlap(figures)
    figures["failures"] = soak.failures
    print(json.dumps(figures, indent=2))
    if args.summary:
        Path(args.summary).write_text(json.dumps(figures, indent=2) + "\n")
    return 1 if soak.failures else 0


if __name__ == "__main__":
    sys.exit(main())
