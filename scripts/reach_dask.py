#!/usr/bin/env python3
"""The reach benchmark on a Dask cluster (docs/PYTHON.md, Batch studies on Dask).

Runs `tendril bench --reach N --seed S`'s tasks x modes as Dask tasks, on a LocalCluster of K
worker processes (127.0.0.1) or on a running scheduler, writes the same JSON lines as
`tendril bench --reach N --seed S --json FILE` (record for record, in its order; plan_ms is
wall-clock time and so differs from run to run) and prints the table of `--reach-merge`.
With --sweep KEY=V1,V2,... every task and mode runs once per value of that planner parameter;
each line then carries "sweep": {KEY: V} and a table is printed per value.

  PYTHONPATH=build/release/python scripts/reach_dask.py --reach 6 --seed 1 --workers 2 \\
      --json reach.jsonl
  scripts/reach_dask.py --reach 500 --seed 1 --scheduler tcp://HOST:8786 --json reach.jsonl

Exit codes: 0 done, 2 bad arguments, 3 a task failed or the study timed out.
"""
import argparse
import json
import sys
import time


def run_one(k, seed, mode, sweep):
    """One task in one mode on a worker: its record as a JSON line."""
    import tendril  # on the worker: PYTHONPATH or an installed module (docs/PYTHON.md)

    task = tendril.reach_task(k, seed)
    if sweep is None:
        return tendril.reach_record_json(tendril.run_reach(task, mode))
    key, value = sweep
    record = tendril.run_reach(task, mode, params={key: value})
    line = json.loads(tendril.reach_record_json(record))
    line["sweep"] = {key: value}
    return json.dumps(line, separators=(",", ":")) + "\n"


def parse_sweep(text):
    key, sep, values = text.partition("=")
    if not sep or not key or not values:
        raise ValueError("--sweep must be KEY=V1,V2,... (e.g. mu=0.25,2.5), got '%s'" % text)
    out = []
    for v in values.split(","):
        try:
            out.append(float(v))
        except ValueError:
            raise ValueError("--sweep %s: '%s' is not a number" % (key, v)) from None
    return key, out


def parse_args(argv):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--reach", type=int, required=True, metavar="N", help="tasks 1..N")
    p.add_argument("--seed", type=int, default=1, metavar="S")
    where = p.add_mutually_exclusive_group()
    where.add_argument("--workers", type=int, default=2, metavar="K",
                       help="a LocalCluster of K worker processes (default 2)")
    where.add_argument("--scheduler", metavar="tcp://HOST:8786",
                       help="a running Dask scheduler instead of a LocalCluster")
    p.add_argument("--json", required=True, metavar="FILE", help="the per-task JSON lines")
    p.add_argument("--mode", default="", help="only this mode (default: every mode)")
    p.add_argument("--sweep", default="", metavar="KEY=V1,V2,...",
                   help="a planner parameter's values, each run on every task and mode")
    p.add_argument("--timeout", type=float, default=0, metavar="SECONDS",
                   help="give up after this long (0: never)")
    args = p.parse_args(argv)
    if not 1 <= args.reach <= 1000000:
        p.error("--reach must be in 1..1000000, got %d" % args.reach)
    if args.seed < 0:
        p.error("--seed must be >= 0, got %d" % args.seed)
    if args.scheduler is None and not 1 <= args.workers <= 256:
        p.error("--workers must be in 1..256, got %d" % args.workers)
    if args.timeout < 0:
        p.error("--timeout must be >= 0")
    return p, args


def main(argv):
    parser, args = parse_args(argv)
    import tendril

    modes = tendril.reach_modes()
    if args.mode:
        if args.mode not in modes:
            parser.error("--mode must be one of %s, got '%s'" % (", ".join(modes), args.mode))
        modes = [args.mode]
    sweeps = [None]
    if args.sweep:
        try:
            key, values = parse_sweep(args.sweep)
            params = tendril.PlannerParams()
            for v in values:
                params[key] = v  # the table's key and range, checked before anything runs
        except (ValueError, KeyError, TypeError) as e:
            parser.error(str(e).strip('"'))
        sweeps = [(key, v) for v in values]
    try:
        out = open(args.json, "w")
    except OSError as e:
        parser.error("cannot write '%s': %s" % (args.json, e.strerror))

    from dask.distributed import Client, LocalCluster, wait

    if args.scheduler:
        cluster = None
        client = Client(args.scheduler, timeout=30)
        where = args.scheduler
    else:
        cluster = LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True,
                               host="127.0.0.1", dashboard_address=None)
        client = Client(cluster)
        where = "a LocalCluster of %d workers" % args.workers
    try:
        jobs = [(sweep, k, mode) for sweep in sweeps for k in range(1, args.reach + 1)
                for mode in modes]
        futures = [client.submit(run_one, k, args.seed, mode, sweep, pure=False)
                   for sweep, k, mode in jobs]
        start = time.monotonic()
        done, pending = wait(futures, timeout=args.timeout or None)
        if pending:
            print("reach_dask: %d of %d runs not done after %g s" %
                  (len(pending), len(futures), args.timeout), file=sys.stderr)
            return 3
        failed = [(j, f) for j, f in zip(jobs, futures) if f.status != "finished"]
        if failed:
            (sweep, k, mode), f = failed[0]
            print("reach_dask: task %d %s failed: %r" % (k, mode, f.exception()), file=sys.stderr)
            return 3
        lines = client.gather(futures)
        elapsed = time.monotonic() - start
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    with out:
        out.writelines(lines)
    print("reach benchmark on Dask (%s): %d tasks, seed %d, %d runs in %.1f s" %
          (where, args.reach, args.seed, len(lines), elapsed))
    for sweep in sweeps:
        records = [tendril.parse_reach_record(line) for line, (s, _, _) in zip(lines, jobs)
                   if s == sweep]
        if sweep is not None:
            print("\n%s = %g" % sweep)
        print("%d task runs" % len(records))
        sys.stdout.write(tendril.reach_table(records))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
