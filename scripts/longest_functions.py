#!/usr/bin/env python3
"""The longest C++ functions (and, with --files, the largest files) under the given paths.

Usage:
  scripts/longest_functions.py [--top N] [--lambdas MIN] [--files] [PATH ...]  (default: src include)

A rough but honest brace-matching scanner, python3 stdlib only, so that the same count can
be taken before and after a change on any machine:
  - comments, string and character literals (raw strings too) and preprocessor lines are
    blanked first, so braces inside them do not count;
  - a `{` at namespace, class or `extern` scope opens a function body when the text since
    the previous `;`, `{` or `}` holds a parameter list and is not a class, struct, union,
    enum, namespace or a variable's initialiser (`= ...`); a constructor's braced member
    initialisers (`x_{a}`) belong to its head;
  - a function's length is its lines from the first line of its head (template line
    included) to its closing brace, blank and comment lines included;
  - lambdas are part of the function that holds them; `--lambdas MIN` also lists each
    lambda of at least MIN lines, inside functions or at namespace scope.
Macros that expand to braces, or a `{` hidden by the preprocessor, can mislead it; the
repository has none that matter (check a surprising figure by reading the file).
"""

import argparse
import os
import re
import sys

SOURCE_EXTENSIONS = (".cpp", ".hpp", ".h", ".cc", ".hh", ".cxx", ".ipp")
SCOPE_KEYWORDS = re.compile(r"\b(class|struct|union|enum|namespace|extern)\b")
CONTROL_KEYWORDS = re.compile(r"^\s*(if|for|while|switch|catch|do|else|try)\b")
LAMBDA_HEAD = re.compile(
    r"\[[^\[\]]*\]\s*(\((?:[^()]|\([^()]*\))*\))?\s*"
    r"(?:mutable|constexpr|noexcept|->\s*[\w:<>,\s&*]+?)*\s*$"
)


def blank_non_code(text):
    """The text with comments, literals and preprocessor lines replaced by spaces (newlines kept)."""
    out = []
    i, n = 0, len(text)
    line_start = True
    while i < n:
        c = text[i]
        if line_start and c == "#":
            # A preprocessor line, continued by backslashes.
            j = i
            while j < n and text[j] != "\n":
                j = j + 2 if text[j] == "\\" and j + 1 < n else j + 1
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
            continue
        if c == "/" and text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i))
            i = j
            continue
        if c == "/" and text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
            continue
        raw = re.match(r'(?:u8|u|U|L)?R"([^()\\\s]{0,16})\(', text[i:i + 24])
        if raw and (i == 0 or not (text[i - 1].isalnum() or text[i - 1] == "_")):
            end = text.find(")" + raw.group(1) + '"', i + raw.end())
            j = n if end < 0 else end + len(raw.group(1)) + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
            continue
        if c in "\"'":
            # A digit separator (1'000) is not a character literal.
            if c == "'" and i > 0 and text[i - 1].isalnum() and i + 1 < n and text[i + 1].isalnum():
                if not re.match(r"[uUL]|u8", text[max(0, i - 2):i]):
                    out.append(" ")
                    i += 1
                    continue
            j = i + 1
            while j < n and text[j] != c and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            j = min(n, j + 1)
            out.append(c + " " * (j - i - 2) + c if j - i >= 2 else " " * (j - i))
            i = j
            continue
        out.append(c)
        line_start = c == "\n" or (line_start and c in " \t")
        i += 1
    return "".join(out)


def strip_templates(head):
    """The head without `template <...>` clauses (their `=` are default arguments)."""
    while True:
        m = re.search(r"\btemplate\s*<", head)
        if not m:
            return head
        depth, j = 0, m.end() - 1
        while j < len(head):
            if head[j] == "<":
                depth += 1
            elif head[j] == ">":
                depth -= 1
                if depth == 0:
                    break
            j += 1
        head = head[:m.start()] + " " + head[j + 1:]


def outside_parens(head):
    """The head's characters at parenthesis depth 0."""
    out, depth = [], 0
    for c in head:
        if c == "(":
            depth += 1
        elif c == ")":
            depth = max(0, depth - 1)
        elif depth == 0:
            out.append(c)
    return "".join(out)


def function_name(head):
    """The qualified name before the parameter list, or None when the head is no function."""
    head = strip_templates(head)
    head = re.sub(r"\boperator\s*\(\s*\)", "operator__call", head)
    head = re.sub(r"\boperator\s*([^\w\s(][^\s(]*)", lambda m: "operator__op", head)
    flat = outside_parens(head)
    if "(" not in head or SCOPE_KEYWORDS.search(flat) or "=" in flat or CONTROL_KEYWORDS.match(head):
        return None
    m = re.search(r"([~\w:]+)\s*\(", head)
    if not m:
        return None
    name = m.group(1)
    if name in ("if", "for", "while", "switch", "catch", "return", "sizeof", "decltype"):
        return None
    return name.replace("operator__call", "operator()").replace("operator__op", "operator")


def is_member_initialiser(head):
    """Whether `{` after this head opens a braced member initialiser of a constructor."""
    if re.search(r"\)\s*:[^:]", head) is None:
        return False
    last = head.rstrip()[-1:]
    return last.isalnum() or last in "_>"


def scan(text):
    """[(name, first_line, last_line, kind)] for each function (kind 'function') and lambda."""
    code = blank_non_code(text)
    line_of = []
    line = 1
    for c in code:
        line_of.append(line)
        if c == "\n":
            line += 1
    found = []
    # Each open brace: (kind, name, head_start_index). kind: scope | function | block | lambda
    stack = []
    head_start = 0
    i, n = 0, len(code)
    while i < n:
        c = code[i]
        if c == ";":
            head_start = i + 1
        elif c == "{":
            head = code[head_start:i]
            in_function = any(k in ("function", "lambda", "block") for k, _, _ in stack)
            lam = LAMBDA_HEAD.search(head)
            if in_function:
                kind, name = ("lambda", "lambda") if lam else ("block", None)
            elif is_member_initialiser(head) and function_name(head) is not None:
                # Skip the initialiser's balanced braces; the head goes on.
                depth = 0
                while i < n:
                    depth += code[i] == "{"
                    depth -= code[i] == "}"
                    if depth == 0:
                        break
                    i += 1
                i += 1
                continue
            elif lam and "(" not in head[: lam.start()]:
                kind, name = "lambda", "lambda"
            else:
                name = function_name(head)
                kind = "function" if name else ("scope" if SCOPE_KEYWORDS.search(head) else "block")
            first = head_start + (len(head) - len(head.lstrip()))
            stack.append((kind, name, first))
            head_start = i + 1
        elif c == "}":
            if stack:
                kind, name, first = stack.pop()
                if kind in ("function", "lambda"):
                    start_line = line_of[min(first, n - 1)]
                    found.append((name, start_line, line_of[i], kind))
            head_start = i + 1
        i += 1
    return found


def source_files(paths):
    for p in paths:
        if os.path.isfile(p):
            yield p
            continue
        for root, dirs, files in os.walk(p):
            dirs.sort()
            for f in sorted(files):
                if f.endswith(SOURCE_EXTENSIONS):
                    yield os.path.join(root, f)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("paths", nargs="*", default=["src", "include"])
    ap.add_argument("--top", type=int, default=15, help="how many to list (default 15)")
    ap.add_argument("--lambdas", type=int, metavar="MIN", default=0,
                    help="also list lambdas of at least MIN lines")
    ap.add_argument("--files", action="store_true", help="also list the largest files by lines")
    args = ap.parse_args()

    functions, lambdas, sizes = [], [], []
    for path in source_files(args.paths):
        with open(path, encoding="utf-8", errors="replace") as f:
            text = f.read()
        sizes.append((text.count("\n") + (0 if text.endswith("\n") or not text else 1), path))
        for name, first, last, kind in scan(text):
            entry = (last - first + 1, path, first, name)
            (functions if kind == "function" else lambdas).append(entry)

    functions.sort(key=lambda e: (-e[0], e[1], e[2]))
    print(f"# {args.top} longest functions ({len(functions)} scanned), lines from head to closing brace")
    for length, path, first, name in functions[: args.top]:
        print(f"{length:6d}  {path}:{first}  {name}")
    if args.lambdas > 0:
        big = sorted((e for e in lambdas if e[0] >= args.lambdas), key=lambda e: (-e[0], e[1], e[2]))
        print(f"\n# lambdas of at least {args.lambdas} lines ({len(big)})")
        for length, path, first, _ in big:
            print(f"{length:6d}  {path}:{first}  lambda")
    if args.files:
        sizes.sort(key=lambda e: (-e[0], e[1]))
        print(f"\n# {args.top} largest files ({len(sizes)} scanned), lines")
        for length, path in sizes[: args.top]:
            print(f"{length:6d}  {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
