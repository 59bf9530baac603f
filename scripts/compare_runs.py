#!/usr/bin/env python3
"""Summaries of run folders for the distributional comparisons of docs/results.md.

Each argument is NAME=DIR, DIR holding seed<N>/report.json of `limbic run` or `limbic
experiment` (unfinished `*.tmp` folders are skipped). Per run: the first solved episode (1-based;
never = episodes + 1 in the mean), the final return (mean of the last 5 episodes), the mean
return over episodes 11 to the end and the solved episodes. Per folder: their median and MAD over
seeds. `--seeds 0,1,2` limits the seeds; `--json FILE` also writes every number.
"""
import argparse
import glob
import json
import os
import statistics as st


def runs(folder, seeds):
    out = {}
    for f in sorted(glob.glob(os.path.join(folder, "seed[0-9]*", "report.json"))):
        name = os.path.basename(os.path.dirname(f))
        if not name[4:].isdigit():
            continue
        s = int(name[4:])
        if seeds is None or s in seeds:
            out[s] = json.load(open(f))
    return out


def summary(reports):
    per_seed = []
    for s, r in sorted(reports.items()):
        returns = [e["return"] for e in r["episodes"]]
        first = r["first_solved_episode"]
        per_seed.append({
            "seed": s,
            "first_solved": None if first is None else first + 1,
            "final_return": st.mean(returns[-5:]),
            "mean_return_11_on": st.mean(returns[10:]),
            "solved_episodes": sum(e["solved"] for e in r["episodes"]),
            "episodes": len(returns),
        })
    finals = [p["final_return"] for p in per_seed]
    med = st.median(finals)
    firsts = [p["first_solved"] or p["episodes"] + 1 for p in per_seed]
    return {
        "seeds": len(per_seed),
        "mean_first_solved": st.mean(firsts),
        "never_solved": sum(p["first_solved"] is None for p in per_seed),
        "median_final_return": med,
        "mad_final_return": st.median([abs(f - med) for f in finals]),
        "mean_return_11_on": st.mean(p["mean_return_11_on"] for p in per_seed),
        "solved_episodes": sum(p["solved_episodes"] for p in per_seed),
        "per_seed": per_seed,
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("folders", nargs="+", metavar="NAME=DIR")
    ap.add_argument("--seeds", help="comma-separated seeds to keep")
    ap.add_argument("--json", help="write the summaries here too")
    a = ap.parse_args()
    seeds = None if a.seeds is None else {int(x) for x in a.seeds.split(",")}
    table = {}
    for arg in a.folders:
        name, folder = arg.split("=", 1)
        reports = runs(folder, seeds)
        if not reports:
            print(f"{name}: no finished runs in {folder}")
            continue
        s = table[name] = summary(reports)
        firsts = ", ".join("—" if p["first_solved"] is None else str(p["first_solved"])
                           for p in s["per_seed"])
        print(f"{name:24s} seeds {s['seeds']:2d}  first solved {firsts}  mean {s['mean_first_solved']:.1f}  "
              f"median final {s['median_final_return']:.1f} (MAD {s['mad_final_return']:.1f})  "
              f"mean 11+ {s['mean_return_11_on']:.1f}  solved {s['solved_episodes']}")
    if a.json:
        with open(a.json, "w") as f:
            json.dump(table, f, indent=1)


if __name__ == "__main__":
    main()
