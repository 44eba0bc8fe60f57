#!/usr/bin/env python3
"""Fails when a file of src/hairfab/<layer>/ includes a layer above its own.

The order is read from the fenced block after the "## Layer order" heading of
docs/architecture.md (lowest first, one rank per line; layers on one line are
peers and may not include each other), so the document and the tree cannot
drift apart. hairfab/testing/ (test fixtures) may be included by *_test.cpp
files only.

usage: check_layers.py REPO_ROOT          check the tree
       check_layers.py --self-test REPO_ROOT  prove that a violation fails
"""
import pathlib
import re
import sys

INCLUDE = re.compile(r'^\s*#\s*include\s+"hairfab/([a-z_]+)/')


def layer_order(doc: pathlib.Path) -> dict[str, int]:
    text = doc.read_text()
    match = re.search(r"^## Layer order\s*\n.*?```[a-z]*\n(.*?)```", text, re.S | re.M)
    if not match:
        sys.exit(f"{doc}: no fenced block after a '## Layer order' heading")
    rank = {}
    for i, line in enumerate(l for l in match.group(1).splitlines() if l.strip()):
        for name in re.findall(r"[a-z_]+", line.split("#")[0]):
            rank[name] = i
    return rank


def violations(root: pathlib.Path) -> list[str]:
    rank = layer_order(root / "docs" / "architecture.md")
    src = root / "src" / "hairfab"
    errors = []
    for path in sorted(src.glob("*/*")):
        if path.suffix not in (".h", ".cpp"):
            continue
        own = path.parent.name
        if own == "testing":
            continue
        if own not in rank:
            errors.append(f"{path.relative_to(root)}: layer '{own}' is not in docs/architecture.md's order")
            continue
        for number, line in enumerate(path.read_text().splitlines(), 1):
            m = INCLUDE.match(line)
            if not m:
                continue
            other = m.group(1)
            where = f"{path.relative_to(root)}:{number}"
            if other == "testing":
                if not path.name.endswith("_test.cpp"):
                    errors.append(f"{where}: only tests may include hairfab/testing/")
            elif other not in rank:
                errors.append(f"{where}: includes unknown layer '{other}'")
            elif other != own and rank[other] >= rank[own]:
                relation = "a peer" if rank[other] == rank[own] else "a higher layer"
                errors.append(f"{where}: layer '{own}' includes {relation}, '{other}'")
    return errors


def self_test(root: pathlib.Path) -> int:
    """A strands header that includes geometry, a peer include and a fixture
    outside a test must each be reported; a lower include must not."""
    import tempfile
    with tempfile.TemporaryDirectory() as tmp:
        fake = pathlib.Path(tmp)
        (fake / "docs").mkdir()
        (fake / "docs" / "architecture.md").write_text((root / "docs" / "architecture.md").read_text())
        files = {
            "strands/up.h": '#include "hairfab/geometry/remesh.h"\n',
            "printable/peer.cpp": '#include "hairfab/mvs/depth.h"\n',
            "render/fixture.cpp": '#include "hairfab/testing/testing.h"\n',
            "render/fine.cpp": '#include "hairfab/spatial/ray_caster.h"\n',
            "render/fine_test.cpp": '#include "hairfab/testing/testing.h"\n',
        }
        for name, text in files.items():
            path = fake / "src" / "hairfab" / name
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text(text)
        found = violations(fake)
    expected = ["strands/up.h", "printable/peer.cpp", "render/fixture.cpp"]
    ok = len(found) == len(expected) and all(any(e in f for f in found) for e in expected)
    print("check_layers self-test:", "ok" if ok else f"FAILED, found {found}")
    return 0 if ok else 1


def main() -> int:
    args = sys.argv[1:]
    if args and args[0] == "--self-test":
        return self_test(pathlib.Path(args[1] if len(args) > 1 else ".").resolve())
    root = pathlib.Path(args[0] if args else ".").resolve()
    errors = violations(root)
    for e in errors:
        print(e, file=sys.stderr)
    print(f"check_layers: {len(errors)} violation(s)")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
