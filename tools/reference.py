#!/usr/bin/env python3
"""Writes docs/reference.md from the public headers and the reference examples.

Every field table (the X-macros BONDLAW_*_FIELDS), every plain struct, enum
and declaration listed below is parsed from include/bondlaw/*.hpp, and each
example is included verbatim from tests/programs/reference/, so the
reference cannot drift from the code: ctest reference_current regenerates it
and fails on any difference. Standard library only.

    python3 tools/reference.py                 # writes docs/reference.md
    python3 tools/reference.py --output FILE   # writes FILE instead
"""

import argparse
import os
import re
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
HEADERS = os.path.join(ROOT, "include", "bondlaw")
EXAMPLES = os.path.join("tests", "programs", "reference")


class ReferenceError(Exception):
    """A declaration the reference names is not where it should be."""


_texts = {}


def header(name):
    if name not in _texts:
        with open(os.path.join(HEADERS, name), encoding="utf-8") as f:
            _texts[name] = f.read()
    return _texts[name]


# ---------------------------------------------------------------- C++ text


def blank_literals(code):
    """The code with comments and the contents of string and character literals
    blanked (their braces and semicolons must not count), same length and lines."""
    out, i, n = [], 0, len(code)
    while i < n:
        c = code[i]
        if code.startswith("//", i):
            j = code.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i))
            i = j
        elif code.startswith("/*", i):
            j = code.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append("".join(ch if ch == "\n" else " " for ch in code[i:j]))
            i = j
        elif c in "\"'" and not (c == "'" and i > 0 and code[i - 1].isalnum()):
            j = i + 1
            while j < n and code[j] != c and code[j] != "\n":
                j += 2 if code[j] == "\\" else 1
            out.append(c + " " * (min(j, n) - i - 1) + (c if j < n else ""))
            i = j + 1
        else:
            out.append(c)
            i += 1
    return "".join(out)


def split_comment(line):
    """(code, comment) of one line: the text of its `//` or `/* */` comment."""
    blanked = blank_literals(line)
    at = next((i for i, (a, b) in enumerate(zip(line, blanked)) if a != b and line.startswith(("//", "/*"), i)), -1)
    if at < 0:
        return line, ""
    if line.startswith("//", at):
        return line[:at], line[at + 2:].strip()
    end = line.find("*/", at + 2)
    return line[:at] + line[end + 2:], line[at + 2:end].strip()


def split_top(text, separator=","):
    """Splits at separators outside (), <>, {}, []."""
    parts, depth, start = [], 0, 0
    for i, c in enumerate(text):
        if c in "(<{[":
            depth += 1
        elif c in ")>}]":
            depth -= 1
        elif c == separator and depth == 0:
            parts.append(text[start:i])
            start = i + 1
    parts.append(text[start:])
    return [p.strip() for p in parts]


def matching(text, open_at, pair="{}"):
    """The index just past the bracket that closes the one at open_at."""
    depth = 0
    blanked = blank_literals(text)
    for i in range(open_at, len(text)):
        if blanked[i] == pair[0]:
            depth += 1
        elif blanked[i] == pair[1]:
            depth -= 1
            if depth == 0:
                return i + 1
    raise ReferenceError("unbalanced %s" % pair)


def comment_lines(lines, index):
    """The `//` comment lines right above lines[index], less the `// `."""
    out = []
    i = index - 1
    while i >= 0 and lines[i].strip().startswith("//"):
        out.insert(0, re.sub(r"^// ?", "", lines[i].strip()).rstrip())
        i -= 1
    return out


def one_line(comment):
    return " ".join(" ".join(comment).split())


def comment_above(lines, index):
    """The `//` comment lines right above lines[index], as one line."""
    return one_line(comment_lines(lines, index))


def file_comment_lines(name):
    """The comment that opens a header."""
    out = []
    for line in header(name).splitlines():
        if not line.startswith("//"):
            break
        out.append(re.sub(r"^// ?", "", line).rstrip())
    return out


def file_comment(name):
    return one_line(file_comment_lines(name))


def prose(comment):
    """Comment lines as Markdown: paragraphs; lines indented further are a
    list where they start with `- `, else kept as written (formulas, code)."""
    blocks, paragraph, kept = [], [], []

    def flush():
        if paragraph:
            blocks.append(text(" ".join(paragraph)))
            paragraph.clear()
        if kept:
            if all(k.lstrip().startswith("- ") for k in kept):
                blocks.append("\n".join("- " + text(k.lstrip()[2:]) for k in kept))
            else:
                indent = min(len(k) - len(k.lstrip()) for k in kept)
                blocks.append("```text\n" + "\n".join(k[indent:] for k in kept) + "\n```")
            kept.clear()

    for line in comment:
        if not line.strip():
            flush()
        elif line.startswith("  "):
            if paragraph:
                flush()
            kept.append(line)
        else:
            if kept:
                flush()
            paragraph.append(line.strip())
    flush()
    return "\n\n".join(blocks)


def as_comment(comment):
    """Comment lines for a code block."""
    return "".join("//" + (" " + line if line else "") + "\n" for line in comment)


def find_line(name, pattern, nth=None):
    lines = header(name).splitlines()
    hits = [i for i, line in enumerate(lines) if re.search(pattern, line)]
    if nth is not None:
        if len(hits) <= nth:
            raise ReferenceError("%s: /%s/ has no match %d" % (name, pattern, nth))
        return lines, hits[nth]
    if len(hits) != 1:
        raise ReferenceError("%s: /%s/ matches %d lines, not one" % (name, pattern, len(hits)))
    return lines, hits[0]


def declaration(name, pattern, nth=None, whole=False):
    """(declaration, comment above) of the declaration whose line matches `pattern`:
    from its template head to the body (replaced by `;`), dedented."""
    lines, at = find_line(name, pattern, nth)
    start = at
    while start > 0 and lines[start - 1].strip().startswith(("template", "requires")):
        start -= 1
    text = "\n".join(lines[start:])
    blanked = blank_literals(text)
    name_at = len("\n".join(lines[start:at])) + (1 if at > start else 0)
    depth, opened, end = 0, False, None
    for i in range(name_at, len(text)):
        c = blanked[i]
        if c in "(<[" or (whole and c == "{"):
            depth += 1
            opened = opened or c == "("
        elif c in ")>]" or (whole and c == "}"):
            depth -= 1
        elif depth == 0 and c in "{;" and not (whole and c == "{"):
            end = i + (1 if whole else 0)
            break
        elif depth == 0 and c == ":" and opened and blanked[i - 1] != ":" and blanked[i + 1] != ":":
            end = i  # a constructor's initializer list
            break
    if end is None:
        raise ReferenceError("%s: the declaration at /%s/ does not end" % (name, pattern))
    head = [line.rstrip() for line in text[:end].rstrip().splitlines()]
    indent = len(head[0]) - len(head[0].lstrip())
    head = [line[indent:] if line[:indent].strip() == "" else line.strip() for line in head]
    return "\n".join(head) + ("" if whole else ";"), comment_lines(lines, start)


def body_of(text, opening):
    """The text between the braces of the first `opening` match (a regex ending at `{`)."""
    m = re.search(opening, text)
    if not m:
        raise ReferenceError("no /%s/" % opening)
    brace = m.end() - 1
    return text[brace + 1:matching(text, brace) - 1], m.start()


def members(body):
    """The statements of a class body at its own level:
    dicts of access, code (one line), head (the declaration as written), leading
    and trailing comment; a function's body is left out."""
    statements, pending, current, lead = [], [], [], []
    access = "public"
    depth = paren = 0
    head_done = None
    for raw in body.splitlines():
        code, comment = split_comment(raw)
        stripped = code.strip()
        if not current:
            if not stripped:
                pending = pending + [comment] if comment else []
                continue
            if stripped in ("public:", "private:", "protected:"):
                access = stripped[:-1]
                pending = []
                continue
            if stripped.startswith("#"):
                continue
            if re.fullmatch(r"BONDLAW_\w+_FIELDS\(\w+\)", stripped):
                statements.append({"access": access, "table": stripped, "lead": pending})
                pending = []
                continue
            lead, pending = pending, []
        blanked = blank_literals(code)
        ended = False
        for i, c in enumerate(blanked):
            if c == "(":
                paren += 1
            elif c == ")":
                paren -= 1
            elif c == "{":
                if depth == 0 and paren == 0 and head_done is None:
                    head_done = "".join(current) + code[:i]
                depth += 1
            elif c == "}":
                depth -= 1
                if depth == 0 and paren == 0 and is_function(head_done):
                    ended = True
            elif c == ";" and depth == 0 and paren == 0:
                ended = True
        current.append(code + "\n")
        trailing = comment
        if ended:
            text = "".join(current)
            head = head_done if is_function(head_done) else text
            statements.append({"access": access, "code": " ".join(text.split()), "head": head.rstrip(),
                               "lead": lead, "trailing": trailing, "function": is_function(head)})
            current, lead, head_done = [], [], None
    return statements


def without_template(code):
    code = code.strip()
    if code.startswith("template"):
        code = code[matching(code, code.index("<"), "<>"):].strip()
    return code


def is_function(code):
    if code is None:
        return False
    code = without_template(code)
    if code.startswith(("using ", "static_assert", "typedef ")):
        return False
    paren = code.find("(")
    if paren < 0:
        return False
    stops = [i for i in (code.find("="), code.find("{")) if i >= 0]
    return not stops or paren < min(stops)


def data_members(body):
    """Rows (names, type, initializers, comment) of a plain struct's data members."""
    rows = []
    for s in members(body):
        if "code" not in s or s["function"] or s["access"] != "public":
            continue
        code = s["code"].rstrip(";").strip()
        if code.startswith(("using ", "static ", "friend ", "static_assert")):
            continue
        code = re.sub(r"\[\[[^\]]*\]\]\s*", "", code)
        declarators = split_top(code)
        first = declarators[0]
        init_at = [i for i in (top_index(first, "="), top_index(first, "{")) if i >= 0]
        cut = min(init_at) if init_at else len(first)
        m = re.fullmatch(r"(.*?)\s*\b(\w+)\s*", first[:cut])
        if not m:
            raise ReferenceError("cannot read member '%s'" % code)
        type_, names, inits = m.group(1), [m.group(2)], [first[cut:]]
        for d in declarators[1:]:
            n = re.match(r"(\w+)\s*(.*)", d)
            names.append(n.group(1))
            inits.append(n.group(2))
        comment = " ".join(c for c in (one_line(s["lead"]), s["trailing"]) if c)
        rows.append({"names": names, "type": type_, "inits": inits, "comment": comment})
    return rows


def top_index(text, char):
    depth = 0
    for i, c in enumerate(text):
        if c in "(<[":
            depth += 1
        elif c in ")>]":
            depth -= 1
        elif c == "{" and char != "{":
            depth += 1
        elif c == "}" and char != "{":
            depth -= 1
        elif c == char and depth == 0:
            return i
    return -1


def field_table(name, macro):
    """(comment above the macro, rows) of a field table: each row the FIELD
    arguments and its comment; a comment block before fields without their own
    comment describes each of them (the second and later: `same_as`)."""
    lines = header(name).splitlines()
    _, at = find_line(name, r"#define %s\(FIELD\)" % macro)
    rows, block, group = [], [], None
    i = at + 1
    while True:
        line = lines[i]
        more = line.rstrip().endswith("\\")
        line = line.rstrip().rstrip("\\")
        comments = re.findall(r"/\*(.*?)\*/", line)
        code = re.sub(r"/\*.*?\*/", "", line).strip()
        if code.startswith("FIELD("):
            args = split_top(code[len("FIELD("):code.rindex(")")])
            own = " ".join(c.strip() for c in comments)
            if own:
                comment, same_as = " ".join(block + [own]), None
                block, group = [], None
            elif block:
                comment, same_as = " ".join(block), None
                block, group = [], args[0]
            elif group:
                comment, same_as = rows[-1]["comment"], group
            else:
                raise ReferenceError("%s: field %s of %s has no comment" % (name, args[0], macro))
            rows.append({"args": args, "comment": comment, "same_as": same_as})
        elif comments:
            block.append(" ".join(c.strip() for c in comments))
            group = None
        if not more:
            break
        i += 1
    return comment_above(lines, at), rows


def enum(name, enum_name):
    lines, at = find_line(name, r"enum class %s\b" % enum_name)
    text = "\n".join(lines[at:])
    body = text[text.index("{") + 1:text.index("}")]
    values = [v.split("=")[0].strip() for v in split_top(body) if v]
    return comment_above(lines, at), values


# ---------------------------------------------------------------- Markdown

UNIT_WORDS = {"m", "N", "s", "rad", "kg", "Pa", "J", "1"}


def is_unit(text):
    words = re.split(r"[ /]", text)
    return all(re.sub(r"\^-?\d+$", "", w) in UNIT_WORDS for w in words if w) and any(words)


def units_of(comment):
    """(meaning, units): the comment less its bracketed SI units, and those units."""
    units = []

    def take(m):
        if not is_unit(m.group(1)):
            return m.group(0)
        if m.group(1) not in units:
            units.append(m.group(1))
        return ""

    meaning = re.sub(r"\s*\[([^\[\]]+)\]", take, comment)
    meaning = re.sub(r"\s+([;,.:)])", r"\1", meaning).strip()
    meaning = re.sub(r"^[;,:.]\s*", "", meaning)
    return meaning, units


def text(s):
    """Header prose as Markdown text."""
    return s.replace("\\", "\\\\").replace("*", "\\*").replace("<", "&lt;").replace("|", "\\|")


def code(s):
    return "`%s`" % s if s else ""


def simplify_init(init):
    init = init.strip()
    if init.startswith("="):
        init = init[1:].strip()
    if init == "{}":
        return ""
    return re.sub(r"\bT\(([^()]*)\)", r"\1", init)


def table(header_row, rows):
    out = ["| " + " | ".join(header_row) + " |", "|" + "---|" * len(header_row)]
    out += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(out)


def struct_table(rows, with_defaults=None):
    if with_defaults is None:
        with_defaults = any(simplify_init(i) for r in rows for i in r["inits"])
    out = []
    for r in rows:
        meaning, units = units_of(r["comment"])
        cells = [", ".join(code(n) for n in r["names"]), code(r["type"])]
        if with_defaults:
            cells.append(", ".join(code(simplify_init(i)) for i in r["inits"] if simplify_init(i)))
        out.append(cells + [", ".join(units), text(meaning)])
    head = ["member", "type"] + (["default"] if with_defaults else []) + ["unit", "meaning"]
    return table(head, out)


def condition(expr):
    return "always" if expr == "true" else code(expr)


COLUMNS = {"T": "`T*`", "Vec3<T>": "`std::array<T*, 3>` (x, y, z)", "BondStrength<T>": "`std::array<T*, 4>`"}


def column_of(type_):
    return COLUMNS.get(type_, "`std::uint8_t*`")


def field_rows(rows, extra):
    """Table rows of a field table: name, type, the extra columns, column, unit, meaning."""
    out = []
    for r in rows:
        args = r["args"]
        meaning, units = units_of(r["comment"])
        if r["same_as"]:
            meaning = "(the comment of `%s`)" % r["same_as"]
        cells = [code(args[0]), code(args[1])] + [f(args) for f in extra]
        out.append(cells + [column_of(args[1]), ", ".join(units), text(meaning)])
    return out


class Doc:
    def __init__(self):
        self.parts = []
        self.toc = []

    def add(self, s=""):
        self.parts.append(s)

    def section(self, level, title, anchor):
        self.add('<a id="%s"></a>\n%s %s\n' % (anchor, "#" * level, title))
        if level <= 3:
            self.toc.append((level, title, anchor))


def example_link(name):
    return "[%s](#example-%s)" % (name + ".cpp", name.replace("_", "-"))


def example_text(name):
    with open(os.path.join(ROOT, EXAMPLES, name + ".cpp"), encoding="utf-8") as f:
        return f.read()


def class_comment(file, at):
    """The comment above the class or struct that starts at text offset `at`
    (above its template line); else none."""
    lines = header(file)[:at].splitlines()
    index = len(lines)
    while index > 0 and lines[index - 1].strip().startswith("template"):
        index -= 1
    return comment_lines(lines, index)


def struct_section(doc, file, type_name, title, anchor, level=3, description=None):
    body, at = body_of(header(file), r"\bstruct %s\s*\{" % re.escape(type_name))
    doc.section(level, title, anchor)
    comment = description if description is not None else class_comment(file, at)
    doc.add(("`<bondlaw/%s>`. " % file) + prose(comment) + "\n")
    doc.add(struct_table(data_members(body)) + "\n")


def values_section(doc, file, class_name, anchor):
    body, at = body_of(header(file), r"class %s \{" % class_name)
    comment = class_comment(file, at) or file_comment_lines(file)
    values, _ = body_of(body, r"struct Values \{")
    doc.section(3, "%s&lt;T&gt;" % class_name, anchor)
    doc.add("`<bondlaw/%s>`. %s\n" % (file, prose(comment)))
    doc.add("The members of `%s<T>::Values`, read as `parameters.values().NAME` or `parameters->NAME`:\n"
            % class_name)
    doc.add(struct_table(data_members(values)) + "\n")


def enum_item(file, name, suffix=""):
    comment, values = enum(file, name)
    return "- `enum class %s`: %s. %s%s" % (name, ", ".join(code(v) for v in values), text(comment), suffix)


def synopsis(file, opening, skip=()):
    """The class head and its public members as declared (bodies left out), with their comments."""
    text_ = header(file)
    body, at = body_of(text_, opening)
    m = re.search(opening, text_)
    head_lines = text_[:m.end()].splitlines()[-1:]
    if len(text_[:at].splitlines()) and text_[:at].splitlines()[-1].strip().startswith("template"):
        head_lines.insert(0, text_[:at].splitlines()[-1].strip())
    out = [as_comment(class_comment(file, at)).rstrip("\n")] if class_comment(file, at) else []
    out += head_lines + ([" public:"] if head_lines[-1].lstrip().startswith("class") else [])
    for s in members(body):
        if s["access"] != "public":
            continue
        if "table" in s:
            macro = s["table"].split("(")[0]
            out.append("  // a column member per field of %s, named as the field" % macro)
            continue
        head = s["head"].strip("\n")
        if any(re.search(p, head) for p in skip):
            continue
        if s["lead"]:
            out.append("  " + as_comment(s["lead"]).rstrip("\n").replace("\n", "\n  "))
        lines = head.splitlines()
        indent = min(len(l) - len(l.lstrip()) for l in lines if l.strip())
        head = "\n".join("  " + l[indent:] for l in lines).rstrip()
        if s["function"]:
            head += ";"
        elif s["trailing"]:
            head += "  // " + s["trailing"]
        out.append(head)
    out.append("};")
    return "\n".join(out)


# ---------------------------------------------------------------- entry points

# (title, anchor, header, [declarations: a line pattern, or (header, pattern)],
# where the description comes from: "above" (the comment above the first
# declaration; the others' comments stay with them) or "file" (the header's
# opening comment), the example that uses it, the names that example must use).
ENTRY_POINTS = [
    ("`ContactLaw`: the law and its parameters", "contactlaw", "contact.hpp",
     [r"^class ContactLaw \{", r"using State = ", r"using Bond = ", r"using Result = ", r"using Event = ",
      r"explicit ContactLaw\(", r"ParticleParameters<T>& particle\(\) const", r"BondMaterial<T>& material\(\) const",
      r"FailureFit<T>& fit\(\) const", r"PostFailureParameters<T>& post_failure\(\) const"],
     "file", "scalar_step", ["ContactLaw<T> law{", "law.particle()->density", "law.particle().values()"]),
    ("`make_bond`, `make_bond_from_ratio`, `make_bond_constants`", "make-bond", "contact.hpp",
     [r"Bond make_bond\(", r"Bond make_bond_from_ratio\(", ("bond.hpp", r"BondConstants<T, F> make_bond_constants\(")],
     "above", "scalar_step", ["law.make_bond("]),
    ("`form_bond`", "form-bond", "contact.hpp", [r"State form_bond\("], "above", "scalar_step", ["law.form_bond("]),
    ("`step`, `step_bond`", "step", "contact.hpp",
     [r"Result step\(const State& state, const Bond& bond", r"Result step_bond\(",
      r"Result step\(const State& state, const ContactKinematics"],
     "above", "scalar_step", ["law.step(state, bond, k)", "law.step_bond(", "law.step(state, k)"]),
    ("`step_in_place`, `step_bond_in_place`, `advance`", "step-in-place", "contact.hpp",
     [r"Event step_in_place\(State& state, const Bond& bond", r"Event step_bond_in_place\(",
      r"Event step_in_place\(State& state, const ContactKinematics", r"Event advance\("],
     "above", "scalar_step", ["law.step_in_place("]),
    ("`critical_time_step`, `solid_sphere`, `stiffness`", "critical-time-step", "contact.hpp",
     [r"CriticalTimeStep<T> critical_time_step\(const State& s", r"ContactStiffness<T> stiffness\(",
      ("timestep.hpp", r"CriticalTimeStep<T> critical_time_step\(T Kn"),
      ("timestep.hpp", r"critical_time_step\(const ContactStiffness<T>& k"),
      ("timestep.hpp", r"SphereBody<T> solid_sphere\("), ("timestep.hpp", r"SphereInertia<T> contact_inertia\(")],
     "above", "scalar_step", ["law.critical_time_step(", "bondlaw::solid_sphere("]),
    ("`bond_failure`, `elastic_energy`: queries", "queries", "contact.hpp",
     [r"FailureDiagnostics<T> bond_failure\(", r"ContactEnergy<T> elastic_energy\("], "above", None, []),
    ("`contact_kinematics`, `checked_contact_kinematics`", "contact-kinematics", "kinematics.hpp",
     [r"ContactKinematics<T> contact_kinematics\(", r"ContactKinematics<T> checked_contact_kinematics\(",
      r"ContactKinematics<T> relative_contact_kinematics\("],
     "above", "scalar_step", ["bondlaw::checked_contact_kinematics(", "bondlaw::contact_kinematics("]),
    ("`sphere_loads`", "sphere-loads", "kinematics.hpp", [r"SphereLoads<T> sphere_loads\("], "above",
     "scalar_step", ["bondlaw::sphere_loads("]),
    ("`tensile_breaking_opening`, `breaking_opening_warning`", "breaking-opening", "bond.hpp",
     [r"T tensile_breaking_opening\(", r"std::string breaking_opening_warning\(", r"T coordinate_resolution\("],
     "above", "scalar_step", ["bondlaw::tensile_breaking_opening(", "bondlaw::breaking_opening_warning("]),
    ("`step_batch`, `step_batch_bonds`", "step-batch", "batch.hpp",
     [r"^std::size_t step_batch\(", r"^std::size_t step_batch_bonds\("], "above", "batch_step",
     ["bondlaw::step_batch(", "bondlaw::step_batch_bonds("]),
    ("`build_kinematics`, `add_sphere_loads`", "build-kinematics", "host_arrays.hpp",
     [r"^void build_kinematics\(KinematicsArrays<T>& out, const SphereArrays<T>& spheres, StridedScalars",
      r"^void build_kinematics\(KinematicsArrays<T>& out, const SphereArrays<T>& spheres, const Index\*",
      r"^void add_sphere_loads\(const SphereLoadArrays<T>& out, StridedScalars",
      r"^void add_sphere_loads\(const SphereLoadArrays<T>& out, const Index\*",
      r"^void build_kinematics_range\(", r"^std::size_t first_invalid_kinematics\("],
     "above", "host_arrays", ["bondlaw::build_kinematics(", "bondlaw::add_sphere_loads("]),
    ("Host array views", "host-array-views", "host_arrays.hpp",
     [r"^auto record_vectors\(", r"^auto record_scalars\(", r"StridedVectors<P> interleaved\(",
      r"StridedVectors<P> column_vectors\(", r"StridedScalars<P> column\(", r"^struct NoWrap \{"],
     "file", "host_arrays", ["bondlaw::record_vectors(", "bondlaw::record_scalars(", "bondlaw::column_vectors<",
                             "bondlaw::column<"]),
    ("`save_contacts`, `load_contacts`, `layout_tag`, one contact's text line", "checkpoint", "checkpoint.hpp",
     [r"^enum class CheckpointFormat", r"^void save_contacts\(", r"^void load_contacts\(", r"^std::string layout_tag\(",
      r"^inline std::string feature_names\(", r"^void write_text_contact\(", r"^void read_text_contact\("],
     "file", "checkpoint", ["bondlaw::save_contacts(", "bondlaw::load_contacts(", "bondlaw::layout_tag<"]),
    ("`cement_pair`, `bond_size_for_content`", "cementation", "cementation.hpp",
     [r"^BondSite<T> cement_pair\(", r"^std::vector<BondSite<T>> cement\(", r"^T bond_content\(",
      r"^T bond_size_for_content\("],
     "file", "cementation", ["bondlaw::cement_pair(", "bondlaw::bond_size_for_content(", "bondlaw::bond_content("]),
    ("`assign_columns`, `column_count`", "assign-columns", "batch.hpp",
     [r"^constexpr void assign_columns\(", r"^constexpr int column_count\("], "above", None, []),
    ("Eigen and raw-array adapters", "eigen", "eigen.hpp",
     [r"Vec3<typename Derived::Scalar> to_vec3\(", r"Eigen::Matrix<T, 3, 1> to_eigen\(",
      r"ContactKinematics<T> contact_kinematics\(const Eigen::MatrixBase",
      r"ContactKinematics<T> contact_kinematics\(const T\* x", r"inline void add_sphere_loads\("],
     "file", None, []),
]

# Classes shown as a synopsis of their public members: (title, anchor, header,
# [openings of the classes], patterns of members to leave out, example, names it uses).
SYNOPSES = [
    ("`ContactArrays<T, F>`: contact storage and its operations", "contactarrays", "batch.hpp",
     [r"class ContactArrays \{"], [r"for_each_column_buffer"], "batch_step",
     ["bondlaw::ContactArrays<T>", "contacts.push_back(", "contacts.gather(", "contacts.erase_swap(",
      "contacts.permute(", "ContactArrays<T>::fresh"]),
    ("`ContactView<T, F>`, `KinematicsView<T>`, `LoadsView<T>`: column views", "views", "batch.hpp",
     [r"struct ContactView \{", r"struct KinematicsView : KinematicsColumns<const T> \{", r"struct LoadsView \{"],
     [r"for_each_column\("], "batch_step", ["contacts.view()", "kinematics.view()", "loads.view()", ".slice("]),
    ("`KinematicsArrays<T>`, `LoadArrays<T>`: kinematics and load storage", "kinematicsarrays", "batch.hpp",
     [r"class KinematicsArrays \{", r"class LoadArrays \{"], [], "batch_step",
     ["bondlaw::KinematicsArrays<T>", "kinematics.set(", "bondlaw::LoadArrays<T>", "loads.get("]),
    ("`SphereArrays<T>`, `SphereLoadArrays<T>`, `StridedVectors<P>`, `StridedScalars<P>`", "sphere-arrays",
     "host_arrays.hpp",
     [r"struct SphereArrays \{", r"struct SphereLoadArrays \{", r"struct StridedVectors \{", r"struct StridedScalars \{"],
     [], "host_arrays", ["bondlaw::SphereArrays<double>", "bondlaw::SphereLoadArrays<double>"]),
]

EXAMPLE_NAMES = ["scalar_step", "batch_step", "host_arrays", "checkpoint", "cementation"]


def check_uses(example, names, title):
    source = example_text(example)
    for n in names:
        if n not in source:
            raise ReferenceError("%s.cpp, the example of %s, does not use %s" % (example, title, n))


def entry_section(doc, entry):
    title, anchor, file, patterns, source, example, uses = entry
    decls = [declaration(*(p if isinstance(p, tuple) else (file, p)), whole=str(p).startswith("^enum"))
             for p in patterns]
    doc.section(3, title, anchor)
    if source == "file":
        description = prose(file_comment_lines(file))
    else:
        if not decls[0][1]:
            raise ReferenceError("%s: /%s/ has no comment" % (file, patterns[0]))
        description = prose(decls[0][1])
        decls[0] = (decls[0][0], [])
    doc.add("`<bondlaw/%s>`\n" % file)
    doc.add("```cpp\n" + "\n\n".join(as_comment(c) + d for d, c in decls) + "\n```\n")
    doc.add(description + "\n")
    if example:
        check_uses(example, uses, title)
        doc.add("Example: %s.\n" % example_link(example))


def synopsis_section(doc, entry):
    title, anchor, file, openings, skip, example, uses = entry
    doc.section(3, title, anchor)
    doc.add("`<bondlaw/%s>`\n" % file)
    doc.add("```cpp\n" + "\n\n".join(synopsis(file, o, skip) for o in openings) + "\n```\n")
    if example:
        check_uses(example, uses, title)
        doc.add("Example: %s.\n" % example_link(example))


# ---------------------------------------------------------------- the document

READING = """\
Everything is in namespace `bondlaw`, in headers `<bondlaw/NAME.hpp>` (`<bondlaw/bondlaw.hpp>`
includes all but `eigen.hpp`). `T` is the number type (`double` or `float`), `F` a `Features`
value (`full_model` by default). Units are SI; normal forces are positive in compression.

- **Vectors** are `bondlaw::Vec3<T>`, a plain aggregate with members `x`, `y`, `z` (`vec3.hpp`:
  `+`, `-`, `*` by a scalar, `dot`, `cross`, `norm`, `squared_norm`). The per-contact functions
  take `Vec3<T>`, not `std::array<T, 3>`: write `bondlaw::Vec3<double>{0, 0, 1e-4}`. The host
  array views (`record_vectors`) read any three-scalar member (`T[3]`, `std::array<T, 3>`,
  `Vec3<T>`, `Eigen::Vector3d`).
- **Members that a feature keeps** are declared `Maybe<condition, type, tag> name`: with the
  condition true this *is* `type` (`Maybe<true, BondStrength<double>, 4>` is
  `BondStrength<double>`), so it is read as the plain member: `bond.strength.Rnt`,
  `state.rolling_moment.x`, `event.diagnostics.normal_force`. With the condition false it is
  `Absent<tag>`, an empty struct without members: reading it does not compile, so code for
  any feature set reads it under `if constexpr (F.rolling) ...` (`State::features` and
  `Bond::features` give `F`). The *kept when* column of each table below is that condition.
- **Parameters** are classes around a `Values` aggregate, validated when built:
  `law.particle()` returns a `const ParticleParameters<T>&` (a reference to the law's own
  copy, never a pointer); its `values()` returns the `const Values&`, and its `operator->`
  returns `const Values*` to the same values, so `law.particle()->density` and
  `law.particle().values().density` read the same number. The same holds for `material()`,
  `fit()`, `post_failure()` and `CementationParameters`.
- **Declarations** below are copied from the headers (function bodies left out):
  `BONDLAW_HOST_DEVICE` marks a function that CUDA device code may call (empty on the CPU),
  `BONDLAW_INLINE` one that is forced inline; `requires(bool(F.bonds))` marks one that exists
  only with bonds.
- **Columns**: the batched path keeps each field as structure-of-arrays columns: the views'
  members `ContactView::states` and `ContactView::bonds`, `KinematicsView` (from its base
  `KinematicsColumns`) and `LoadsView` have a column member per field of the tables below,
  named as the field; the *column* entry says what pointer(s) it is (null where the feature is
  off). `contacts.view().states.shear_force[2][i]` is the z component of contact i's shear force.
- A blank *unit*: the header's comment gives none (numbers without dimension, flags, kinds).
"""




def generate():
    doc = Doc()
    body = Doc()

    # 1. Parameters (Section 4.1) and the switches.
    body.section(2, "1. Parameters", "parameters")
    body.add("Each set's `Values` defaults are the paper's basic parameter set; the class's constructor "
             "throws `std::invalid_argument` naming a parameter out of its range.\n")
    values_section(body, "parameters.hpp", "ParticleParameters", "particleparameters")
    values_section(body, "parameters.hpp", "BondMaterial", "bondmaterial")
    values_section(body, "strength.hpp", "FailureFit", "failurefit")
    envelope = class_comment("strength.hpp", body_of(header("strength.hpp"), r"struct EnvelopeFit \{")[1])
    struct_section(body, "strength.hpp", "EnvelopeFit", "EnvelopeFit&lt;T&gt;", "envelopefit",
                   description=envelope + [""] + comment_lines(*find_line("strength.hpp", r"T strength_factor\(")))
    values_section(body, "post_failure.hpp", "PostFailureParameters", "postfailureparameters")
    body.add("\n".join(enum_item("post_failure.hpp", e) for e in ("CrushedNormal", "SlipMeasure", "ShrinkingMoments"))
             + "\n")
    struct_section(body, "post_failure.hpp", "LinearContactShrink", "LinearContactShrink&lt;T&gt;",
                   "linearcontactshrink")
    struct_section(body, "features.hpp", "Features", "Features", "features",
                   description=file_comment_lines("features.hpp") + [""]
                   + comment_lines(*find_line("features.hpp", r"^namespace feature \{")))
    sets = [declaration("features.hpp", r"inline constexpr Features %s\b" % n, whole=True)
            for n in ("full_model", "full_model_with_energy", "unbonded_only", "minimal_bonded")]
    body.add("The named sets:\n")
    body.add("```cpp\n" + "\n".join(as_comment(c) + d for d, c in sets) + "\n```\n")

    # 2. Bond constants (Table 2, Eqs. 3-11).
    comment, rows = field_table("bond.hpp", "BONDLAW_BOND_CONSTANT_FIELDS")
    body.section(2, "2. Bond constants: `BondConstants<T, F>`", "bondconstants")
    body.add("`<bondlaw/bond.hpp>`. %s\n\nThe table `BONDLAW_BOND_CONSTANT_FIELDS`: %s Made by "
             "`make_bond`; in the batched path the columns `ContactView::bonds.NAME`. Initial: a "
             "default-constructed `BondConstants` (an unbonded contact's).\n"
             % (prose(file_comment_lines("bond.hpp")), text(comment)))
    body.add(table(["field", "type", "kept when", "initial", "column", "unit", "meaning"],
                   field_rows(rows, [lambda a: condition(a[2]),
                                     lambda a: "zero" if a[3] == "{}" else code(a[3])])) + "\n")
    struct_section(body, "strength.hpp", "BondStrength", "BondStrength&lt;T&gt;", "bondstrength")
    body.add("Read as `bond.strength.Rnt` (the member `strength` is a `BondStrength<T>`, not an array).\n")
    body.add(enum_item("state.hpp", "BondKind", " `to_string(kind)` names it.") + "\n")

    # 3. Contact state (Fig. 3, Section 2.5).
    comment, rows = field_table("state.hpp", "BONDLAW_CONTACT_STATE_FIELDS")
    body.section(2, "3. Contact state: `ContactState<T, F>`", "contactstate")
    body.add("`<bondlaw/state.hpp>`, the table `BONDLAW_CONTACT_STATE_FIELDS`: %s\n\n`ContactState<T, F>{}` "
             "is a fresh unbonded contact, `form_bond` makes a bonded one; in the batched path the "
             "columns `ContactView::states.NAME`.\n" % text(comment))
    body.add(table(["field", "type", "kept when", "springs", "changes", "column", "unit", "meaning"],
                   field_rows(rows, [lambda a: condition(a[2]), lambda a: a[3], lambda a: a[4].replace("_", " ")]))
             + "\n")

    # 4. Kinematics.
    comment, rows = field_table("kinematics.hpp", "BONDLAW_KINEMATICS_FIELDS")
    body.section(2, "4. Kinematics: `ContactKinematics<T>`", "contactkinematics")
    body.add("`<bondlaw/kinematics.hpp>`, the table `BONDLAW_KINEMATICS_FIELDS`: %s Made by "
             "`contact_kinematics` (or `checked_contact_kinematics`, `build_kinematics`).\n" % text(comment))
    kin = field_rows(rows, [])
    for r in data_members(body_of(header("kinematics.hpp"), r"struct ContactKinematics \{")[0]):
        meaning, units = units_of(r["comment"])
        kin.append([code(r["names"][0]), code(r["type"]), "`KinematicsView::dt` (one per batch)", ", ".join(units),
                    text(meaning)])
    body.add(table(["field", "type", "column", "unit", "meaning"], kin) + "\n")

    # 5. Loads.
    comment, rows = field_table("kinematics.hpp", "BONDLAW_LOADS_FIELDS")
    body.section(2, "5. Loads: `ContactLoads<T>`, `SphereLoads<T>`", "contactloads")
    body.add("`<bondlaw/kinematics.hpp>`, the table `BONDLAW_LOADS_FIELDS`: %s\n" % text(comment))
    body.add(table(["field", "type", "column", "unit", "meaning"], field_rows(rows, [])) + "\n")
    struct_section(body, "kinematics.hpp", "SphereLoads", "SphereLoads&lt;T&gt;", "sphereloads",
                   description=comment_lines(*find_line("kinematics.hpp", r"SphereLoads<T> sphere_loads\("))
                   + ["(sphere_loads)."])

    # 6. Events and diagnostics.
    body.section(2, "6. Events and diagnostics", "events")
    struct_section(body, "state.hpp", "BreakageEvent", "BreakageEvent&lt;T, F&gt;", "breakageevent",
                   description=["What a step reports of breakage (`StepResult::event`, the in-place steps' "
                                "return, `step_batch`'s `on_breakage`)."])
    body.add("```cpp\n%s\n```\n" % declaration("state.hpp", r"bool occurred\(\) const")[0])
    struct_section(body, "state.hpp", "BreakageDiagnostics", "BreakageDiagnostics&lt;T&gt;", "breakagediagnostics")
    body.add(enum_item("failure.hpp", "FailureMode", "Eq. 13's modes; `to_string(mode)` names it.") + "\n")
    struct_section(body, "failure.hpp", "FailureDiagnostics", "FailureDiagnostics&lt;T&gt;", "failurediagnostics")

    # 7. Results.
    body.section(2, "7. Results", "results")
    struct_section(body, "state.hpp", "StepResult", "StepResult&lt;T, F&gt;", "stepresult",
                   description=["What the pure steps (`step`, `step_bond`) return: the state after the step, "
                                "the loads, the event."])
    struct_section(body, "timestep.hpp", "CriticalTimeStep", "CriticalTimeStep&lt;T&gt;", "criticaltimestep",
                   description=file_comment_lines("timestep.hpp"))
    body.add("```cpp\n%s\n```\n" % declaration("timestep.hpp", r"T min\(\) const")[0])
    struct_section(body, "timestep.hpp", "SphereBody", "SphereBody&lt;T&gt;", "spherebody")
    struct_section(body, "timestep.hpp", "SphereInertia", "SphereInertia&lt;T&gt;", "sphereinertia",
                   description=comment_lines(*find_line("timestep.hpp", r"SphereInertia<T> contact_inertia\(")))
    struct_section(body, "unbonded.hpp", "ContactStiffness", "ContactStiffness&lt;T&gt;", "contactstiffness",
                   description=["The stiffness a contact presents (`ContactLaw::stiffness`): Kn, Ks [N/m], "
                                "Kr, Kt [N m/rad]."])

    # 8. Section 3.
    body.section(2, "8. Cementation (Section 3)", "cementation-types")
    values_section(body, "cementation.hpp", "CementationParameters", "cementationparameters")
    struct_section(body, "cementation.hpp", "CandidatePair", "CandidatePair&lt;T&gt;", "candidatepair")
    struct_section(body, "cementation.hpp", "BondSite", "BondSite&lt;T&gt;", "bondsite")

    # 9. Entry points.
    body.section(2, "9. Entry points", "entry-points")
    body.add("Each with its declarations as the header has them and the header's comments; the "
             "examples (section 10) are compiled and run by ctest `reference_example_NAME`.\n")
    for entry in ENTRY_POINTS:
        entry_section(body, entry)
    for entry in SYNOPSES:
        synopsis_section(body, entry)

    # 10. Examples.
    body.section(2, "10. Examples", "examples")
    body.add("Each is a whole program in `%s/`, compiled with warnings as errors and run by ctest "
             "`reference_example_NAME` (a wrong result exits with 1).\n" % EXAMPLES)
    for name in EXAMPLE_NAMES:
        body.section(3, name + ".cpp", "example-" + name.replace("_", "-"))
        body.add("```cpp\n" + example_text(name).rstrip("\n") + "\n```\n")

    doc.add("# Reference: the public types and entry points\n")
    doc.add("<!-- Generated by tools/reference.py from include/bondlaw/*.hpp and %s/*.cpp: "
            "do not edit; run `python3 tools/reference.py` (ctest reference_current checks that "
            "this file is current). -->\n" % EXAMPLES)
    doc.add("Every struct a host reads or fills, with each field's type, unit and meaning, and every "
            "function a host calls, with its declaration and a complete example. The field tables "
            "come from the headers' X-macros, the rest from the declarations and their comments; "
            "[contact-law.md](contact-law.md) is the narrative guide.\n")
    doc.add("## Reading the types\n")
    doc.add(READING)
    doc.add("## Contents\n")
    for level, title, anchor in body.toc:
        doc.add("%s- [%s](#%s)" % ("  " * (level - 2), title, anchor))
    doc.add("")
    return "\n".join(doc.parts + body.parts).rstrip("\n") + "\n"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--output", default=os.path.join(ROOT, "docs", "reference.md"))
    args = parser.parse_args()
    try:
        result = generate()
    except (ReferenceError, OSError) as e:
        print("tools/reference.py: %s" % e, file=sys.stderr)
        return 1
    with open(args.output, "w", encoding="utf-8") as f:
        f.write(result)
    return 0


if __name__ == "__main__":
    sys.exit(main())
