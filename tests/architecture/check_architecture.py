#!/usr/bin/env python3
"""Checks docs/architecture.md against the code.

Reads the dependency table of docs/architecture.md (rows `| `part/` | what | `a/`, `b/` |`)
and the project's #include "..." lines, and fails (exit 1, one line a problem) when
- a part the table names is not a folder,
- an arrow it draws (part -> b) has no include behind it,
- a file of a part includes another part's header along an arrow the table does not draw,
- a folder with C++ sources is in no row (tests/ excepted: it may include every part),
- a part has no README.md, or the root README's layout table names a folder that is missing.
"""
import pathlib
import re
import sys

SOURCE = re.compile(r"\.(hpp|cpp|h|c)$")
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)
ROW = re.compile(r"^\|\s*`([^`]+)/`\s*\|[^|]*\|([^|]*)\|\s*$")


def read_table(doc: str):
    section = doc.split("## Dependencies", 1)
    if len(section) != 2:
        sys.exit("docs/architecture.md: no '## Dependencies' section")
    table = {}
    for line in section[1].splitlines():
        m = ROW.match(line)
        if m:
            table[m.group(1)] = set(re.findall(r"`([^`]+)/`", m.group(2)))
    return table


def part_of(path: str, parts):
    """The longest part that is a prefix of path (hal/host/x.hpp -> hal/host)."""
    best = None
    for p in parts:
        if path.startswith(p + "/") and (best is None or len(p) > len(best)):
            best = p
    return best


def main(root: pathlib.Path) -> int:
    table = read_table((root / "docs/architecture.md").read_text())
    problems = []
    for part in table:
        if not (root / part).is_dir():
            problems.append(f"part {part}/ is not a folder")
        if not (root / part / "README.md").is_file() and "/" not in part:
            problems.append(f"part {part}/ has no README.md")
    used = {p: set() for p in table}
    for f in sorted(root.rglob("*")):
        rel = f.relative_to(root).as_posix()
        if not SOURCE.search(rel) or rel.startswith(("build/", ".git/", "tests/")):
            continue
        src = part_of(rel, table)
        if src is None:
            problems.append(f"{rel}: its folder is in no row of the dependency table")
            continue
        for inc in INCLUDE.findall(f.read_text(errors="replace")):
            dst = part_of(inc, table)
            if dst is None or dst == src:
                continue
            used[src].add(dst)
            if dst not in table[src]:
                problems.append(f"{rel}: includes {inc}, but {src}/ -> {dst}/ is no arrow")
    for src, arrows in table.items():
        for dst in sorted(arrows - used[src]):
            problems.append(f"arrow {src}/ -> {dst}/ has no include behind it")
    readme = (root / "README.md").read_text()
    layout = readme.split("## Layout", 1)[-1].split("\n## ", 1)[0]
    for folder in re.findall(r"^\|\s*`([^`]+)/`", layout, re.M):
        if not (root / folder).is_dir():
            problems.append(f"README.md layout names {folder}/, which is not a folder")
    for p in problems:
        print(p)
    print(f"{len(table)} parts, {sum(len(a) for a in table.values())} arrows, "
          f"{len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ".").resolve()))
