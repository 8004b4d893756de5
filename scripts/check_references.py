#!/usr/bin/env python3
"""Fails on a reference that does not resolve inside the repository.

Usage: python3 scripts/check_references.py [ROOT]   (ROOT defaults to the repository of this script)
       python3 scripts/check_references.py --self-test   (the checker on a tree with planted errors)

Scans every tracked text file (git ls-files, plus untracked files not ignored; without git, a walk
of ROOT that skips build*/ and .git) for
  (a) Markdown links [text](target) in .md files: the target file or directory must exist
      (relative to the linking file), and a #anchor into a .md file must name one of its headings
      (GitHub's heading slugs); URLs are not followed;
  (b) backticked repository paths such as `bulk/README.md`, `docs/model.md#closed-forms`,
      `data/tables/beta_reference.csv`, and bare ones in comments and text (docs/model.md#worked-examples):
      a path counts when its first directory exists in the tree or, for bare paths, when it starts
      with a top-level directory and ends in a known extension; it must resolve relative to the
      file or to ROOT;
  (c) citations of files that are not in the repository: the old design-notes file, the shared
      folder beside the repository, the paper's source file, or any path into a folder named
      after the paper (unless the tree has one).
Prints one line per problem (file:line: message) and exits 1 if there is any; exit 0 otherwise.
"""
import os
import re
import subprocess
import sys

EXTENSIONS = ("md", "csv", "hpp", "cpp", "h", "py", "sh", "json", "png", "txt", "cmake", "in", "bin")

# Built from pieces so that this file does not match its own patterns.
FORBIDDEN = [
    (re.compile("DESIGN" + r"\.md"), "cites the design-notes file, which is not in the repository"),
    (re.compile(r"design" + " notes", re.IGNORECASE), "cites the design-notes file, which is not in the repository"),
    (re.compile(r"\.\./" + "shared"), "cites a folder outside the repository"),
    (re.compile("pap" + "er/000_"), "cites the paper's source file: cite Tiwari, Bose & Kumaran, arXiv:2509.00474"),
]
PAPER_DIR = re.compile(r"(?<![\w./-])pap" + "er/")

MD_LINK = re.compile(r"!?\[(?:[^\]\\]|\\.)*\]\(\s*<?([^)\s>]+)>?(?:\s+\"[^\"]*\")?\s*\)")
BACKTICKED = re.compile(r"`([^`\s]+)`")
FENCE = re.compile(r"^\s*(```|~~~)")
SCHEME = re.compile(r"^[a-zA-Z][a-zA-Z0-9+.-]*:")


def tracked_files(root):
    try:
        out = subprocess.run(
            ["git", "-C", root, "ls-files", "-z", "--cached", "--others", "--exclude-standard"],
            check=True, capture_output=True).stdout
        files = [f for f in out.decode("utf-8", "surrogateescape").split("\0") if f]
        return sorted({f for f in files if os.path.isfile(os.path.join(root, f))})
    except (OSError, subprocess.CalledProcessError):
        files = []
        for dirpath, dirnames, filenames in os.walk(root):
            rel = os.path.relpath(dirpath, root)
            dirnames[:] = [d for d in dirnames
                           if not (rel == "." and (d.startswith("build") or d in (".git", "runs")))
                           and d != "__pycache__"]
            for name in filenames:
                files.append(os.path.normpath(os.path.join(rel, name)))
        return sorted(files)


def slug(heading):
    """GitHub's anchor of a Markdown heading."""
    text = re.sub(r"!?\[([^\]]*)\]\([^)]*\)", r"\1", heading.strip())
    text = re.sub(r"[^\w\- ]", "", text.lower())
    return text.replace(" ", "-")


class Tree:
    def __init__(self, root, files):
        self.root = root
        self.files = set(files)
        self.dirs = {""}
        for f in files:
            d = os.path.dirname(f)
            while d and d not in self.dirs:
                self.dirs.add(d)
                d = os.path.dirname(d)
        self.top_dirs = sorted({f.split("/", 1)[0] for f in files if "/" in f})
        self._anchors = {}

    def exists(self, rel):
        rel = os.path.normpath(rel)
        if rel == ".":
            return True
        return rel in self.files or rel in self.dirs

    def anchors(self, rel):
        if rel not in self._anchors:
            found, counts, in_fence = set(), {}, False
            with open(os.path.join(self.root, rel), encoding="utf-8", errors="replace") as fh:
                for line in fh:
                    if FENCE.match(line):
                        in_fence = not in_fence
                    m = None if in_fence else re.match(r"^\s{0,3}#{1,6}\s+(.*?)\s*#*\s*$", line)
                    if m:
                        s = slug(m.group(1))
                        n = counts.get(s, 0)
                        counts[s] = n + 1
                        found.add(s if n == 0 else f"{s}-{n}")
            self._anchors[rel] = found
        return self._anchors[rel]


def resolve(tree, base_dir, target):
    """The repository path `target` names from a file in base_dir, or None."""
    for start in (base_dir, ""):
        rel = os.path.normpath(os.path.join(start, target))
        if not rel.startswith("..") and tree.exists(rel):
            return rel
    return None


def check_target(tree, src, target, problems, lineno, what):
    path, _, anchor = target.partition("#")
    base = os.path.dirname(src)
    if path:
        rel = resolve(tree, base, path)
        if rel is None:
            problems.append(f"{src}:{lineno}: {what} {target}: no such file or directory in the tree")
            return
    else:
        rel = src
    if anchor and rel.endswith(".md") and rel in tree.files and anchor not in tree.anchors(rel):
        problems.append(f"{src}:{lineno}: {what} {target}: {rel} has no heading #{anchor}")


def expand_shorthand(token):
    """`scene.hpp/.cpp` names scene.hpp and scene.cpp."""
    parts = token.split("/")
    if len(parts) >= 2 and parts[-1].startswith(".") and "." in parts[-2]:
        stem = parts[-2].rsplit(".", 1)[0]
        head = "/".join(parts[:-2])
        prefix = head + "/" if head else ""
        return [prefix + parts[-2], prefix + stem + parts[-1]]
    return [token]


def looks_like_path(tree, base_dir, token):
    if "/" not in token or token.startswith("/") or SCHEME.match(token):
        return False
    if any(c in token for c in "*?<>{}$=…|\\,;()[]'\""):
        return False
    path = token.partition("#")[0].rstrip("/")
    first = path.split("/", 1)[0]
    if first in (".", ".."):
        return True
    if os.path.normpath(os.path.join(base_dir, first)) in tree.dirs or first in tree.dirs:
        return True
    return False


def check_file(tree, src, problems):
    try:
        with open(os.path.join(tree.root, src), "rb") as fh:
            raw = fh.read()
    except OSError:
        return
    if b"\0" in raw:
        return
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError:
        return
    base = os.path.dirname(src)
    is_md = src.endswith(".md")
    bare = re.compile(r"(?<![\w./-])((?:%s)/[\w./-]*\.(?:%s))(#[\w-]+)?(?![\w/])" % (
        "|".join(re.escape(d) for d in tree.top_dirs), "|".join(EXTENSIONS)))
    in_fence = False
    for lineno, line in enumerate(text.splitlines(), 1):
        for pattern, message in FORBIDDEN:
            if pattern.search(line):
                problems.append(f"{src}:{lineno}: {message}: {line.strip()}")
        if "paper" not in tree.dirs and PAPER_DIR.search(line):
            problems.append(f"{src}:{lineno}: cites the paper as a folder, which is not in the repository "
                            f"(cite Tiwari, Bose & Kumaran, arXiv:2509.00474): {line.strip()}")
        fence = is_md and FENCE.match(line)
        if fence:
            in_fence = not in_fence
        seen = set()
        if is_md and not in_fence and not fence:
            for m in MD_LINK.finditer(line):
                target = m.group(1)
                if SCHEME.match(target):
                    continue
                seen.add(target)
                check_target(tree, src, target, problems, lineno, "link")
        if not (is_md and (in_fence or fence)):
            for m in BACKTICKED.finditer(line):
                token = m.group(1).rstrip(".:,;")
                if token in seen or not looks_like_path(tree, base, token):
                    continue
                seen.add(token)
                path, sep, anchor = token.partition("#")
                for p in expand_shorthand(path):
                    check_target(tree, src, p + sep + anchor, problems, lineno, "path")
        for m in bare.finditer(line):
            token = m.group(1) + (m.group(2) or "")
            if token in seen or any(token in s for s in seen):
                continue
            seen.add(token)
            check_target(tree, src, token, problems, lineno, "path")


def run(root):
    files = tracked_files(root)
    tree = Tree(root, files)
    problems = []
    for f in files:
        check_file(tree, f, problems)
    return files, problems


def self_test():
    """The checker on a small tree with one dangling reference of each kind: each is reported, and
    nothing else is."""
    import tempfile
    design, shared, source = "DESIGN" + ".md", "../" + "shared", "pap" + "er/000_x.txt"
    tree = {
        "notes/a.md": ["# Title", "## Good heading", "[ok](a.md#good-heading) [url](https://example.org/x.md)",
                      "[bad](missing.md)", "[bad anchor](../notes/a.md#nope)", "`notes/missing.csv`",
                      "`notes/a.md#good-heading` and `src/x.hpp/.cpp` and `runs/out`", "see " + design,
                      "```", "stickslip --out notes/a.md", "```", "`src/x.hpp/.h`"],
        "src/x.hpp": ["// notes/a.md#good-heading", "// notes/a.md#bad-anchor", "// (notes/gone.md)",
                      "// " + shared + "/y", "// " + source, "// `pap" + "er/…`"],
        "src/x.cpp": [""],
    }
    expected = {("notes/a.md", 4), ("notes/a.md", 5), ("notes/a.md", 6), ("notes/a.md", 8), ("notes/a.md", 12),
                ("src/x.hpp", 2), ("src/x.hpp", 3), ("src/x.hpp", 4), ("src/x.hpp", 5), ("src/x.hpp", 6)}
    with tempfile.TemporaryDirectory() as root:
        for rel, lines in tree.items():
            os.makedirs(os.path.join(root, os.path.dirname(rel)), exist_ok=True)
            with open(os.path.join(root, rel), "w", encoding="utf-8") as fh:
                fh.write("\n".join(lines) + "\n")
        _, problems = run(root)
    found = set()
    for p in problems:
        rel, line, _ = p.split(":", 2)
        found.add((rel, int(line)))
    ok = found == expected
    for p in problems:
        print(p)
    if not ok:
        print(f"self-test FAILED: missed {sorted(expected - found)}, spurious {sorted(found - expected)}")
        return 1
    print(f"self-test: {len(expected)} planted dangling references found, no spurious ones")
    return 0


def main(argv):
    if len(argv) > 1 and argv[1] == "--self-test":
        return self_test()
    root = os.path.abspath(argv[1] if len(argv) > 1 else os.path.join(os.path.dirname(__file__), ".."))
    files, problems = run(root)
    if not files:
        print(f"check_references: no files found under {root}", file=sys.stderr)
        return 2
    for p in problems:
        print(p)
    if problems:
        print(f"check_references: {len(problems)} dangling reference(s) in {root}", file=sys.stderr)
        return 1
    print(f"check_references: {len(files)} files, every reference resolves")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
