#!/usr/bin/python3
"""Regenerates the figures in README.md and docs/PREP.md that come from the main job's run on the
development corpus, or (--check) fails when they differ from what the current code prints.

The figures live between markers, `<!-- figures:NAME begin -->` ... `<!-- figures:NAME end -->`:
  example          README.md: the output of `scripts/run.sh`'s prep and stats steps
  input-quality    docs/PREP.md: the development corpus's row of the input-quality table
Speeds and times vary from run to run: --check compares everything else (counts, ratios,
sub-sequences, failure reasons, shares) and an update writes the run's own speeds.

Usage: scripts/update-doc-figures.py [--check] [--cli build/bin/edgebench] [--corpus .cache/corpus]
       (scripts/update-doc-figures.sh builds first and fetches the corpus)
"""
import argparse
import datetime
import difflib
import os
import re
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
STATS_TOKENIZERS = "amt,edgerunner,meto,naive,edgerunner-opt,bpt,deepmesh,edgerunner-compact"  # as scripts/run.sh


def run(cmd):
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if r.returncode != 0:
        sys.exit(f"update-doc-figures: {' '.join(cmd)} exited {r.returncode}:\n{r.stdout}")
    return r.stdout


def example_output(cli, corpus):
    """What scripts/run.sh prints for its prep and stats steps, as a user sees it."""
    with tempfile.TemporaryDirectory(prefix="edgebench-doc-figures-") as tmp:
        out = os.path.join(tmp, "prep")
        prep = run([cli, "prep", "--input", corpus, "--out", out])
        stats = run([cli, "stats", "--tokenizer", STATS_TOKENIZERS, "--input", corpus, "--json", os.path.join(tmp, "stats.json")])
    prep = prep.replace(out + "/", "out/prep/")
    lines = [l.rstrip() for l in (prep + stats).splitlines()]
    # Progress lines: stats' own, and prep's before the end (how many a slow machine prints varies).
    partial = re.compile(r"^prep: \d+/\d+ inputs \((?!100%)")
    return [l for l in lines if l and not l.startswith("edgebench stats: ") and not partial.match(l)]


def without_speeds(lines):
    """The lines with every run-dependent figure (speed, time, ETA) replaced by 'X'."""
    table_row = re.compile(r"^(\S+(?:\s+\S+){6})\s+\d+\s+\d+(\s+\S+\s+\S+)$")  # tokenizer stats row
    out = []
    for l in lines:
        l = re.sub(r"\d+(\.\d+)? meshes/s", "X meshes/s", l)
        l = re.sub(r"ETA \d+(\.\d+)? s", "ETA X s", l)
        l = re.sub(r", \d+(\.\d+)? s$", ", X s", l)
        m = table_row.match(l)
        if m and not l.startswith("tokenizer "):
            l = f"{m.group(1)} X X{m.group(2)}"
        out.append(re.sub(r"\s+", " ", l))
    return out


def input_quality_row(lines):
    """docs/PREP.md's development row from the stats 'input quality:' line."""
    q = next((l for l in lines if l.startswith("input quality: ")), None)
    if q is None:
        sys.exit("update-doc-figures: stats printed no 'input quality:' line")
    m = re.match(r"input quality: (\d+) meshes: watertight ([\d.]+%), outward ([\d.]+%) \(of (\d+) with a closed part\), "
                 r"consistently wound ([\d.]+%), non-manifold ([\d.]+%), mostly back-facing from outside ([\d.]+%) "
                 r"\(front-facing share ([\d.]+) on average\)", q)
    if not m:
        sys.exit(f"update-doc-figures: unexpected input quality line: {q}")
    n, wt, out, closed, wound, nm, back, share = m.groups()
    return [f"| development | {n} | {wt} | {out} of {closed} | {wound} | {nm} | {back} | {share} |"]


def marked_block(text, name, path):
    begin, end = f"<!-- figures:{name} begin -->", f"<!-- figures:{name} end -->"
    a, b = text.find(begin), text.find(end)
    if a < 0 or b < a:
        sys.exit(f"update-doc-figures: {path} has no '{begin}' ... '{end}' block")
    return a + len(begin), b


def fenced(lines):
    return "\n```\n" + "\n".join(lines) + "\n```\n"


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--check", action="store_true", help="compare, write nothing; exit 1 on a difference")
    parser.add_argument("--cli", default=os.path.join(ROOT, "build", "bin", "edgebench"))
    parser.add_argument("--corpus", default=os.path.join(ROOT, ".cache", "corpus"))
    args = parser.parse_args()
    if not os.path.isdir(args.corpus):
        sys.exit(f"update-doc-figures: {args.corpus}: no development corpus (scripts/fetch-corpus.sh)")
    lines = example_output(args.cli, args.corpus)
    blocks = [("README.md", "example", lines), (os.path.join("docs", "PREP.md"), "input-quality", input_quality_row(lines))]
    different = False
    for rel, name, new_lines in blocks:
        path = os.path.join(ROOT, rel)
        text = open(path, encoding="utf-8").read()
        a, b = marked_block(text, name, rel)
        old_block = text[a:b]
        if name == "example":
            new_block = fenced(new_lines)
            old_lines = [l for l in old_block.strip().strip("`").strip().splitlines()]
            old_cmp, new_cmp = without_speeds(old_lines), without_speeds(new_lines)
        else:
            old_lines = [l for l in old_block.splitlines() if l.startswith("| development |")]
            new_block = re.sub(r"^\| development \|.*$", new_lines[0], old_block, flags=re.M)
            old_cmp, new_cmp = old_lines, new_lines
        if args.check:
            if old_cmp != new_cmp:
                different = True
                print(f"update-doc-figures: {rel} ({name}) differs from what the code prints now:")
                sys.stdout.writelines(difflib.unified_diff([l + "\n" for l in old_cmp], [l + "\n" for l in new_cmp],
                                                           f"{rel} (speeds as X)", "this run (speeds as X)"))
        elif new_block != old_block:
            text = text[:a] + new_block + text[b:]
            if name == "example":  # the sentence before the block dates the run
                text = re.sub(r"one run on \d{4}-\d{2}-\d{2}", f"one run on {datetime.date.today().isoformat()}", text)
            open(path, "w", encoding="utf-8").write(text)
            print(f"update-doc-figures: updated {rel} ({name})")
    if args.check:
        if different:
            print("update-doc-figures: run scripts/update-doc-figures.sh to regenerate them")
            return 1
        print("update-doc-figures: README.md's example and docs/PREP.md's development figures match this code")
    return 0


if __name__ == "__main__":
    sys.exit(main())
