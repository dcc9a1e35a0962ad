#!/usr/bin/env python3
"""Every repository path and test command that the docs quote must exist.

Reads README.md and docs/*.md. A backticked token is checked when it looks like a path in this
repository: it contains a slash and starts with one of the top-level folders (crates/, python/,
docs/, scripts/, tests/, benches/, examples/, data/, src/) or with a crate's short name
(`gear/src/model.rs` for crates/windtrain-gear/src/model.rs). Globs (`*`), placeholders (`<id>`,
`DIR`, `...`) and URLs are skipped. A quoted `cargo test -p CRATE --test NAME [FILE::]` must name a
package of the workspace, one of its test targets and, with `FILE::`, a module of that target.

Exit 1 with one line per stale reference; run from anywhere (it finds the repository root).
"""

import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
TOP = ("crates/", "python/", "docs/", "scripts/", "tests/", "benches/", "examples/", "data/", "src/")
SKIP = re.compile(r"[*<>{}$]|\.\.\.|://|\bDIR\b|\bFILE\b|\bNAME\b|\bPATH\b")
TICKS = re.compile(r"`([^`\n]+)`")
TEST_CMD = re.compile(r"cargo test -p ([\w-]+) --test (\w+)(?: (\w+)::)?")


def crates():
    return {p.name: p for p in (ROOT / "crates").iterdir() if (p / "Cargo.toml").exists()}


def resolve(token, known):
    """The file a doc token names, or None when the token is not a repository path."""
    token = token.strip().rstrip(".,;:)")
    token = token.split("#")[0].split(":")[0]
    if "/" not in token or " " in token or SKIP.search(token):
        return None
    if token.startswith(TOP):
        return ROOT / token
    head = token.split("/", 1)[0]
    if f"windtrain-{head}" in known and "/src/" in f"/{token}" or token.startswith(f"{head}/tests/"):
        if f"windtrain-{head}" in known:
            return known[f"windtrain-{head}"] / token.split("/", 1)[1]
    return None


def test_targets(crate_dir):
    """Integration-test targets of a crate: tests/NAME.rs and tests/NAME/main.rs."""
    tests = crate_dir / "tests"
    if not tests.is_dir():
        return {}
    out = {}
    for p in tests.iterdir():
        if p.suffix == ".rs":
            out[p.stem] = [p]
        elif (p / "main.rs").exists():
            out[p.name] = list(p.glob("*.rs"))
    return out


def main():
    known = crates()
    docs = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
    stale = []
    for doc in docs:
        for n, line in enumerate(doc.read_text(encoding="utf-8").splitlines(), 1):
            where = f"{doc.relative_to(ROOT)}:{n}"
            for token in TICKS.findall(line):
                path = resolve(token, known)
                if path is not None and not path.exists():
                    stale.append(f"{where}: `{token}` does not exist")
                for crate, target, module in TEST_CMD.findall(token):
                    if crate not in known and crate != "windtrain":
                        stale.append(f"{where}: no package {crate}")
                        continue
                    targets = test_targets(known.get(crate, ROOT))
                    if target not in targets:
                        stale.append(f"{where}: {crate} has no test target {target}")
                    elif module and not any(f.stem == module for f in targets[target]):
                        stale.append(f"{where}: {crate} --test {target} has no module {module}")
    for s in stale:
        print(s)
    print(f"doc references: {len(stale)} stale ({len(docs)} documents checked)")
    return 1 if stale else 0


if __name__ == "__main__":
    sys.exit(main())
