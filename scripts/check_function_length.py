#!/usr/bin/env python3
"""Checks that no function of spmtwin's own code is longer than a limit (80 lines).

Usage: scripts/check_function_length.py [--limit N] [--list K] [--allow FILE] [ROOT]
           checks the C++ files under ROOT's checked folders (default: this repository)
       scripts/check_function_length.py --self-test   shows that a long function is caught

The allow-list (default ROOT/scripts/function_length_allow.txt, if it exists) names the
functions that may stay over the limit for now, one `path:function` a line, each with a `#`
comment saying why; blank lines and whole-line comments are ignored. An entry whose function
is no longer over the limit (or no longer exists) is an error too: the list only shrinks.

A function's length is the number of lines from the first line of its declaration (its
return type, or its template line) to its closing brace, both included, as an editor shows
it. Lambdas, local classes and the bodies of control statements count towards the function
around them; a lambda or a macro body (TEST, PYBIND11_MODULE) at namespace scope is a
function of its own. Comments and string literals are read as blanks, so braces in them do
not count. Exit code 1 and one line per function over the limit (file:line: name, length);
--list K prints the K longest functions whatever their length.
"""
import os
import re
import sys
import tempfile

FOLDERS = ["src", "io", "sim", "apps", "studies", "python", "render", "bench", "examples"]
LIMIT = 80

# A function body's opening brace follows the parameter list's `)` and any qualifiers
# (const, override, noexcept, a trailing return type ...).
FUNCTION_HEAD = re.compile(
    r"\)\s*(?:(?:const|override|final|noexcept|mutable|volatile|try|&&|&)\s*|noexcept\s*\([^()]*\)\s*)*"
    r"(?:->\s*[^;{}()]+)?\s*$")
# A constructor's member initializer list: `Foo::Foo(...) : a_(x), b_{y}` ends before its body.
INITIALIZER_LIST = re.compile(r"\)\s*(?:noexcept\s*)?:\s*[A-Za-z_]")
NAME = re.compile(r"([~A-Za-z_][A-Za-z_0-9:<>~]*(?:operator\s*\S+?)?)\s*\(")


def blank_comments_and_strings(text):
    """`text` with every comment, string and character literal replaced by spaces (newlines kept),
    and every preprocessor line blanked (a macro's braces are not code structure)."""
    out = []
    i, n = 0, len(text)
    line_start = True
    while i < n:
        c = text[i]
        if line_start and c == "#":
            # A preprocessor directive, with its continuation lines.
            while i < n and text[i] != "\n":
                if text[i] == "\\" and i + 1 < n and text[i + 1] == "\n":
                    out.append(" \n")
                    i += 2
                    continue
                out.append(" ")
                i += 1
            continue
        if c == "\n":
            out.append(c)
            i += 1
            line_start = True
            continue
        if c in " \t":
            out.append(c)
            i += 1
            continue
        line_start = False
        if text.startswith("//", i):
            while i < n and text[i] != "\n":
                out.append(" ")
                i += 1
        elif text.startswith("/*", i):
            end = text.find("*/", i + 2)
            end = n if end < 0 else end + 2
            out.append(re.sub(r"[^\n]", " ", text[i:end]))
            i = end
        elif c == "R" and i + 1 < n and text[i + 1] == '"' and (i == 0 or not (text[i - 1].isalnum() or text[i - 1] == "_")):
            open_paren = text.find("(", i + 2)
            delimiter = text[i + 2:open_paren]
            end = text.find(")" + delimiter + '"', open_paren)
            end = n if end < 0 else end + len(delimiter) + 2
            out.append(re.sub(r"[^\n]", " ", text[i:end]))
            i = end
        elif c in "\"'":
            if c == "'" and i > 0 and text[i - 1].isalnum():  # a digit separator: 1'000'000
                out.append(" ")
                i += 1
                continue
            j = i + 1
            while j < n and text[j] != c and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            end = min(j + 1, n)
            out.append(" " * (end - i))
            i = end
        else:
            out.append(c)
            i += 1
    return "".join(out)


def functions(text):
    """(first line, last line, name) of every function defined in C++ `text`."""
    code = blank_comments_and_strings(text)
    found = []
    # Each open scope: (kind, start offset of its head); kind is "function", "inner" (inside
    # a function) or "other" (namespace, class, enum, a braced initializer).
    scopes = []
    head_start = 0  # where the current statement or declaration began
    last_closed = None
    for i, c in enumerate(code):
        if c == "{":
            inside_function = any(kind in ("function", "inner") for kind, _ in scopes)
            if inside_function:
                scopes.append(("inner", i))
            else:
                head = code[head_start:i]
                is_function = bool(FUNCTION_HEAD.search(head)) or (
                    last_closed == "other" and INITIALIZER_LIST.search(head) is not None
                    and code[:i].rstrip().endswith("}"))
                # A braced member initializer inside the list is not the body yet.
                if not is_function and INITIALIZER_LIST.search(head) and not head.rstrip().endswith(")"):
                    scopes.append(("other-init", head_start))
                    continue
                scopes.append(("function" if is_function else "other", head_start))
                if not is_function:
                    head_start = i + 1
            last_closed = None
        elif c == "}":
            if not scopes:
                continue
            kind, start = scopes.pop()
            if kind == "function":
                first = start + (len(code[start:]) - len(code[start:].lstrip()))
                first_line = code.count("\n", 0, first) + 1
                last_line = code.count("\n", 0, i) + 1
                match = NAME.search(code[first:i])
                found.append((first_line, last_line, match.group(1) if match else "?"))
                head_start = i + 1
                last_closed = "function"
            elif kind == "other-init":
                last_closed = "other"  # the head goes on: the initializer list continues
            else:
                if kind == "other":
                    head_start = i + 1
                last_closed = kind if kind != "inner" else None
        elif c == ";" and not any(kind in ("function", "inner", "other-init") for kind, _ in scopes):
            head_start = i + 1
            last_closed = None
    return found


def source_files(root):
    for folder in FOLDERS:
        for directory, _, files in os.walk(os.path.join(root, folder)):
            for name in sorted(files):
                if name.endswith((".h", ".cc")):
                    path = os.path.join(directory, name)
                    yield os.path.relpath(path, root).replace(os.sep, "/"), path


def measure(root):
    """(length, file, first line, name) of every function under `root`'s checked folders."""
    rows = []
    for rel, path in source_files(root):
        with open(path, encoding="utf-8") as source:
            text = source.read()
        for first, last, name in functions(text):
            rows.append((last - first + 1, rel, first, name))
    return sorted(rows, reverse=True)


def read_allow_list(path):
    """{"path:function": line number} from an allow-list file; ValueError for an entry without
    its reason."""
    entries = {}
    with open(path, encoding="utf-8") as f:
        for number, line in enumerate(f, 1):
            text = line.strip()
            if not text or text.startswith("#"):
                continue
            entry, _, reason = text.partition("#")
            entry = entry.strip()
            if not reason.strip() or ":" not in entry:
                raise ValueError(f"{path}:{number}: expected `path:function  # why`, got: {text}")
            entries[entry] = number
    return entries


def check(root, limit, listed, allow_path):
    """Prints the report; 1 when a function is over `limit` and not allowed, or an allowed
    one no longer needs to be."""
    allowed = read_allow_list(allow_path) if allow_path else {}
    rows = measure(root)
    for length, rel, line, name in rows[:listed]:
        print(f"{length:5d}  {rel}:{line}: {name}")
    if listed:
        print()
    over = [row for row in rows if row[0] > limit]
    failing = [row for row in over if f"{row[1]}:{row[3]}" not in allowed]
    still_needed = {f"{rel}:{name}" for _, rel, _, name in over}
    stale = [entry for entry in allowed if entry not in still_needed]
    for length, rel, line, name in over:
        note = "  (allowed for now)" if f"{rel}:{name}" in allowed else ""
        print(f"{rel}:{line}: {name} is {length} lines (limit {limit}){note}")
    for entry in stale:
        print(f"{allow_path}:{allowed[entry]}: {entry} is no longer over {limit} lines: "
              "remove it from the allow-list")
    if failing or stale:
        print(f"function length: {len(failing)} function(s) over {limit} lines"
              + (f", {len(stale)} stale allow-list entr{'y' if len(stale) == 1 else 'ies'}"
                 if stale else ""))
        return 1
    if allowed:
        print(f"function length: no function over {limit} lines but the {len(allowed)} of the "
              f"allow-list ({len(rows)} functions)")
    else:
        print(f"function length: every function within {limit} lines ({len(rows)} functions)")
    return 0


def self_test():
    """A function one line over the limit must be caught, one at the limit must pass, and braces
    in comments, strings, initializers, classes and lambdas must not confuse the count."""
    body = "\n".join(f"  x += {k};" for k in range(LIMIT - 3))
    at_limit = f"int AtLimit(int x) {{\n{body}\n  return x;\n}}\n"  # LIMIT lines
    over = f"int Over(int x) {{\n{body}\n  x += 1;\n  return x;\n}}\n"  # LIMIT + 1 lines
    tricky = ('namespace a {\n'
              'struct S {\n  int f() const { return 1; }\n};\n'
              'const int kTable[] = {1, 2, 3};\n'
              'S::S(int v) : a_{v}, b_(v) {\n  // } { not code\n  const char* s = "}{";\n'
              '  auto l = [&](int y) { return y; };\n  if (v) {\n    v = l(v);\n  }\n}\n'
              '}  // namespace a\n')
    with tempfile.TemporaryDirectory() as root:
        os.makedirs(os.path.join(root, "src"))

        def write(name, text):
            path = os.path.join(root, name)
            with open(path, "w", encoding="utf-8") as f:
                f.write(text)
            return path
        write("src/a.cc", tricky + at_limit)
        clean = measure(root)
        clean_rc = check(root, LIMIT, 0, None)  # an 80-line function passes
        write("src/b.cc", over)
        dirty = measure(root)
        dirty_rc = check(root, LIMIT, 0, None)  # an 81-line one fails
        allow = write("allow.txt", "# why\nsrc/b.cc:Over  # the self-test's long function\n")
        allowed_rc = check(root, LIMIT, 0, allow)  # unless allowed
        os.remove(os.path.join(root, "src", "b.cc"))
        stale_rc = check(root, LIMIT, 0, allow)  # and an allowance no longer needed fails
        bare = write("bare.txt", "src/b.cc:Over\n")
        try:
            check(root, LIMIT, 0, bare)
            bare_refused = False
        except ValueError:
            bare_refused = True  # an entry must say why
    lengths = {name: length for length, _, _, name in clean}
    results = {"lengths": lengths == {"AtLimit": LIMIT, "f": 1, "S::S": 8},
               "over": [r for r in dirty if r[0] > LIMIT] == [(LIMIT + 1, "src/b.cc", 1, "Over")],
               "80 lines pass": clean_rc == 0, "81 lines fail": dirty_rc == 1,
               "allowed passes": allowed_rc == 0, "stale entry fails": stale_rc == 1,
               "entry without a reason refused": bare_refused}
    failed = [name for name, ok in results.items() if not ok]
    print("self-test:", "ok" if not failed else f"FAILED: {', '.join(failed)}; clean {clean}")
    return 0 if not failed else 1


def main(argv):
    if argv == ["--self-test"]:
        return self_test()
    limit, listed, root = LIMIT, 0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
    allow_path = None
    args = list(argv)
    while args:
        arg = args.pop(0)
        if arg == "--limit":
            limit = int(args.pop(0))
        elif arg == "--list":
            listed = int(args.pop(0))
        elif arg == "--allow":
            allow_path = args.pop(0)
        else:
            root = arg
    if allow_path is None:
        default = os.path.normpath(os.path.join(root, "scripts", "function_length_allow.txt"))
        allow_path = default if os.path.exists(default) else None
    try:
        return check(root, limit, listed, allow_path)
    except ValueError as error:
        print(f"function length: {error}")
        return 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
