#!/usr/bin/python3
"""Summary of a `make fuzz` run: one line per target from its libFuzzer log (executions,
exec/s, coverage, corpus), then the report of every target that found something. Exit status
1 when a target exited non-zero or left a reproducer in artifacts/<target>/.

usage: summarize_runs.py FUZZ_DIR TARGET...
"""
import os
import re
import sys


def read(path, default=""):
    try:
        with open(path, errors="replace") as f:
            return f.read()
    except OSError:
        return default


def main():
    fuzz_dir, targets = sys.argv[1], sys.argv[2:]
    failed = []
    print("%-20s %12s %8s %7s %7s %16s %8s  %s" % ("target", "executions", "exec/s", "cov", "ft", "corpus", "rss MB", "verdict"))
    for t in targets:
        log = read(os.path.join(fuzz_dir, "logs", t + ".log"))
        status = read(os.path.join(fuzz_dir, "logs", t + ".status"), "missing").strip()
        stats = dict(re.findall(r"^stat::(\w+):\s+(\d+)", log, re.M))
        progress = re.findall(r"^#\d+\s+\w+\s+cov: (\d+) ft: (\d+) corp: (\d+)/(\S+)", log, re.M)
        cov, ft, units, size = progress[-1] if progress else ("?", "?", "?", "?")
        artifacts_dir = os.path.join(fuzz_dir, "artifacts", t)
        artifacts = sorted(os.listdir(artifacts_dir)) if os.path.isdir(artifacts_dir) else []
        ok = status == "0" and not artifacts
        verdict = "ok" if ok else "FINDING (exit %s%s)" % (status, ", " + ", ".join(artifacts) if artifacts else "")
        print("%-20s %12s %8s %7s %7s %16s %8s  %s" % (
            t, stats.get("number_of_executed_units", "?"), stats.get("average_exec_per_sec", "?"), cov, ft,
            "%s units/%s" % (units, size), stats.get("peak_rss_mb", "?"), verdict))
        if not ok:
            failed.append((t, log, artifacts_dir, artifacts))
    for t, log, artifacts_dir, artifacts in failed:
        lines = log.splitlines()
        first = next((i for i, l in enumerate(lines) if re.search(r"==\d+==|==fvs_fuzz==|ERROR: libFuzzer|terminate called", l)), max(0, len(lines) - 60))
        print("\n== %s: %s" % (t, os.path.join(fuzz_dir, "logs", t + ".log")))
        print("\n".join(lines[first:first + 80]))
        for a in artifacts:
            print("reproducer: %s  (rerun: %s)" % (os.path.join(artifacts_dir, a), "devel/lib/fuzzy_visual_servo/fuzz_%s %s" % (t, os.path.join(artifacts_dir, a))))
    if failed:
        print("\nfuzz: %d of %d targets found something (above)" % (len(failed), len(targets)))
        return 1
    print("fuzz: no findings")
    return 0


if __name__ == "__main__":
    sys.exit(main())
