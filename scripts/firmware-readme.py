#!/usr/bin/env python3
"""Renders the firmware figures of embedded/README.md and README.md from target/firmware.json.

Every figure that `scripts/firmware.sh` measures sits in the READMEs between a pair of markers,
    <!-- firmware:NAME --> ... <!-- /firmware:NAME -->
on their own lines (a block: a table and its bullets) or inside a sentence (inline). This script
renders each NAME from the JSON and either writes it in place or, with --check, fails with a
diff when a README says something else, so a stale figure fails scripts/test-firmware.sh.
Prose outside the markers is left alone. Usage:
    scripts/firmware-readme.py [--check] target/firmware.json embedded/README.md [README.md]
A file named embedded/README.md must hold every embedded span, any other README every top-level
span; an unknown NAME, a missing NAME or an unpaired marker is an error.
"""

import argparse
import difflib
import json
import pathlib
import re
import sys
import textwrap
from decimal import ROUND_HALF_UP, Decimal

GOAL_WORST = 1500  # instructions per f32 step (embedded/examples/host/checks.rs)
GOAL_FLASH = 32 * 1024  # bytes of .text + .rodata, control image
GOAL_STACK = 2 * 1024  # bytes
TICK_US = 1000  # the 1 kHz control period

CLASS = {
    "approach": "approach",
    "activation": "activation",
    "case1": "Case 1",
    "case2": "Case 2",
    "playback": "playback",
    "landing": "landing",
    "fault": "fault",
}
# How each class's state is named where the worst hostile draw came from.
STATE = {"approach": "an Approach state", "case1": "a Case 1 state", "case2": "a Case 2 state",
         "activation": "an activation state", "playback": "a playback state",
         "landing": "a landing state", "fault": "a fault state"}


def dec(x, places):
    """x (a Decimal or int from the JSON) rounded half up to `places` decimals, as text."""
    q = Decimal(1).scaleb(-places)
    return str(Decimal(x).quantize(q, rounding=ROUND_HALF_UP))


def nbytes(n):
    """1856 -> '1 856' (the READMEs group digits by thin groups of three with a space)."""
    return f"{n:,}".replace(",", " ")


def num(x):
    """A Decimal without a trailing .0 when it is whole (2 × 749.5 -> '1499')."""
    x = Decimal(x)
    return str(x.to_integral_value()) if x == x.to_integral_value() else str(x)


def count(n):
    """10000 -> '10⁴'; any other count with its digits grouped."""
    sup = str.maketrans("0123456789", "⁰¹²³⁴⁵⁶⁷⁸⁹")
    s = str(n)
    if n >= 10 and s == "1" + "0" * (len(s) - 1):
        return "10" + str(len(s) - 1).translate(sup)
    return nbytes(n)


def wrap(lines, width=99):
    """Bullets wrapped as the README's prose is, continuation lines under the text."""
    out = []
    for line in lines:
        if not line.lstrip().startswith("- "):
            out.append(line)
            continue
        indent = " " * (len(line) - len(line.lstrip()) + 2)
        out += textwrap.wrap(line, width, subsequent_indent=indent, break_long_words=False,
                             break_on_hyphens=False)
    return out


def met(ok):
    return "Met" if ok else "**Missed**"


def ratio(a, b):
    return dec(Decimal(a) / Decimal(b), 2)


def cycles_row(label, n, c, bold=False):
    us = f"{dec(c['us_zero_wait'], 2)}–{dec(c['us_no_art'], 2)}"
    first = f"**{label}**" if bold else label
    n_txt = f"**{n}**" if bold else str(n)
    return f"| {first} | {n_txt} | {c['cycles_zero_wait']} | {c['cycles_no_art']} | {us} |"


def class_table(labels, instructions, cycles, worst, inputs, press_max):
    """Each class's first tick, then the worst hostile input and the press's dearest tick (a
    later tick of a class can cost more than its first), the larger of the two in bold."""
    rows = ["| class (its first tick) | instructions | cycles, zero-wait | cycles, no ART | µs at 168 MHz |",
            "|---|---|---|---|---|"]
    for k, label in labels.items():
        rows.append(cycles_row(label, instructions[k], cycles[k]))
    rows.append(cycles_row(f"worst of {count(inputs)} hostile inputs", worst, cycles["worst"],
                           bold=worst >= press_max))
    rows.append(cycles_row("dearest tick of the press", press_max, cycles["press"],
                           bold=press_max > worst))
    return rows


def hostile_lines(h):
    """The worst hostile draw per class, with how many draws landed in each class."""
    per = h["draws_and_max_per_class"]
    hit = [f"{CLASS[k]} {m} ({d})" for k, (d, m) in per.items() if d > 0]
    none = [CLASS[k] for k, (d, _) in per.items() if d == 0]
    line = (f"  - Per class, the worst hostile draws were (draws in brackets): "
            + ", ".join(hit) + ".")
    if none:
        line += " No draw was " + " or ".join(f"a{'n' if c[0] in 'aeiou' else ''} {c} tick"
                                            for c in none) + "."
    return [line]


def dearest(cycles):
    """The class (or "worst") whose pessimistic no-ART bound is the largest."""
    k = max(cycles, key=lambda c: cycles[c]["us_no_art"])
    return k, cycles[k]["us_no_art"]


def in_time(cycles, who):
    k, us = dearest(cycles)
    name = ("the worst hostile input" if k == "worst" else "the dearest tick of its press"
            if k == "press" else f"its {CLASS[k]} tick")
    share = dec(Decimal(us) * 100 / TICK_US, 1)
    return (f"- **In time.** {who}'s dearest tick under the pessimistic bound (no ART) is "
            f"{name}, {dec(us, 2)} µs, or {share} % of the 1 ms tick.")


def two_x(median, slowest, n, r):
    return (f"- **Goal: slowest class within 2× of the median.** {met(Decimal(r) <= 2)}. "
            f"The median of the six classes is {median} and {CLASS[slowest]} is {r}× that: "
            f"{n} against {num(Decimal(median) * 2)}.")


def worst_goal(tick_max, h, worst, strategy):
    ok = max(tick_max, worst) <= GOAL_WORST
    return (f"- **Goal: worst case ≤ {nbytes(GOAL_WORST)} instructions.** {met(ok)}. The dearest "
            f"tick of the press is {tick_max} instructions (`strategies.{strategy}.tick_max`); the "
            f"worst of the {count(h['inputs'])} hostile inputs is {worst}, a tick from "
            f"{STATE[h['worst_from']]} "
            f"into {CLASS[h['worst_to']]}.")


# ---- the embedded README's spans ---------------------------------------------------------


def press(j):
    s = j["strategies"]
    labels = {"feedback": "feedback", "adaptive": "adaptive",
              "feedforward": "feedforward (planned for 2.3 mm)", "constant": "constant 1 mm/s"}
    rows = ["| strategy | F_max (N) | F_max bits | position error (mm) | ticks | bit-identical |",
            "|---|---|---|---|---|---|"]
    for k, label in labels.items():
        if k not in s:
            continue
        f = s[k]["firmware"]
        same = "yes" if s[k]["bit_identical"] and f == s[k]["host_f32"] else "**no**"
        rows.append(f"| {label} | {f['f_max_n']} | `{f['f_max_bits']}` | "
                    f"{f['position_error_mm']} | {f['ticks']} | {same} |")
    return rows


def feedback(j):
    labels = dict(CLASS)
    del labels["playback"]
    labels["activation"] = "activation (model placement + reachability)"
    fb = j["strategies"]["feedback"]
    rows = class_table(labels, j["instructions"], j["cycles_168mhz"], j["instructions_worst"],
                       j["hostile"]["inputs"], fb["tick_max"])
    rows.append("")
    rows.append(worst_goal(fb["tick_max"], j["hostile"], j["instructions_worst"], "feedback"))
    rows += hostile_lines(j["hostile"])
    rows.append(two_x(j["instructions_median"], j["instructions_slowest"],
                      j["instructions"][j["instructions_slowest"]], j["slowest_over_median"])
                + f" The JSON says `slowest_within_2x: {str(j['slowest_within_2x']).lower()}`.")
    rows.append(in_time(j["cycles_168mhz"], "Feedback"))
    return rows


def others(j):
    s = j["strategies"]
    keys = ["approach", "activation", "playback", "landing", "fault"]
    rows = ["| strategy | " + " | ".join(CLASS[k] for k in keys)
            + f" | mean tick | dearest press tick | worst of {count(j['hostile']['inputs'])} "
            "hostile inputs |",
            "|---" * (len(keys) + 4) + "|"]
    for k in ("constant", "feedforward"):
        if k not in s:
            continue
        n = s[k]["instructions"]
        rows.append(f"| {k} | " + " | ".join(str(n.get(c, "–")) for c in keys)
                    + f" | {s[k]['tick_mean']} | {s[k]['tick_max']} | "
                    f"{s[k]['instructions_worst']} |")
    return rows


def adaptive(j):
    a = j["adaptive"]
    s = j["strategies"]
    labels = dict(CLASS)
    del labels["playback"]
    labels["activation"] = "activation (placement, reachability by the solid law, estimator start)"
    labels["case1"] = "Case 1 (estimator tick within the settle time, so no update, + regulation)"
    rows = class_table(labels, a["instructions"], a["cycles_168mhz"], a["instructions_worst"],
                       a["hostile"]["inputs"], s["adaptive"]["tick_max"])
    f, fb = a["firmware"], s["feedback"]
    same = "the same number as" if f["ticks"] == fb["firmware"]["ticks"] else \
        f"against {fb['firmware']['ticks']} for"
    rows.append("")
    rows.append(f"- **The press.** F_max is {f['f_max_n']} N (`{f['f_max_bits']}`), the position "
                f"error is {f['position_error_mm']} and it takes {f['ticks']} ticks, {same} "
                f"feedback. The mean tick costs {s['adaptive']['tick_mean']} instructions, against "
                f"{fb['tick_mean']} for feedback in the same image.")
    rows.append(worst_goal(s["adaptive"]["tick_max"], a["hostile"], a["instructions_worst"],
                           "adaptive")
                + f" The JSON's `adaptive.worst_within_goal: {str(a['worst_within_goal']).lower()}`"
                " covers the hostile inputs; `--check` fails if either is over the goal.")
    rows += hostile_lines(a["hostile"])
    rows.append(two_x(a["instructions_median"], a["instructions_slowest"],
                      a["instructions"][a["instructions_slowest"]], a["slowest_over_median"]))
    ai, fi = a["instructions"], j["instructions"]
    rows.append(f"- **Against feedback in the same image.** Activation costs "
                f"{ratio(ai['activation'], fi['activation'])}× feedback's ({ai['activation']} "
                f"against {fi['activation']}), Case 1 {ratio(ai['case1'], fi['case1'])}× "
                f"({ai['case1']} against {fi['case1']}) and Case 2 "
                f"{ratio(ai['case2'], fi['case2'])}× ({ai['case2']} against {fi['case2']}).")
    rows.append(in_time(a["cycles_168mhz"], "The adaptive strategy"))
    return rows


def kernels(j):
    names = {"tanh": "`tanhf`", "sqrt": "`sqrtf` (libm)", "square_root": "`Real::square_root` (VSQRT)", "max": "`fmaxf`", "div": "one VDIV"}
    rows = ["| kernel | instructions |", "|---|---|"]
    for k, n in j["kernels_instructions"].items():
        rows.append(f"| {names.get(k, k)} | {n} |")
    return rows


def flash(j):
    labels = {
        "control_image": "control image (`trowel-press`: the strategies, params, reachability, "
                         "feedforward solve, estimator, plant, loop, runtime)",
        "measurement_image": "measurement image (`trowel-firmware`, with counters, probes, "
                             "hostile draws, report)",
    }
    rows = ["| | `.text` | `.rodata` | `.text + .rodata` | vector table | `.data` | programmed "
            "| goal |", "|---|---|---|---|---|---|---|---|"]
    for k, label in labels.items():
        f = j["flash"][k]
        tr = f["text_rodata"]
        if k == "control_image":
            spare = dec(Decimal(GOAL_FLASH - tr) / 1024, 1)
            goal = (f"< 32 KiB: met, {spare} KiB to spare" if tr < GOAL_FLASH
                    else "< 32 KiB: **missed**")
            total = f"**{nbytes(tr)} B ({dec(Decimal(tr) / 1024, 1)} KiB)**"
        else:
            # The measurement image's code moves by a few bytes with the checkout path (its
            # panic locations name files): whole KiB are what is stable enough to state.
            kib = lambda n: f"≈ {round(n / 1024)} KiB"  # noqa: E731
            rows.append(f"| {label} | {kib(f['text'])} | {kib(f['rodata'])} | {kib(tr)} | "
                        f"{nbytes(f['vector_table'])} B | {nbytes(f['data'])} B | "
                        f"{kib(f['programmed'])} | (not a product; a few bytes vary with the "
                        f"checkout path) |")
            continue
        rows.append(f"| {label} | {nbytes(f['text'])} B | {nbytes(f['rodata'])} B | {total} | "
                    f"{nbytes(f['vector_table'])} B | {nbytes(f['data'])} B | "
                    f"{nbytes(f['programmed'])} B | {goal} |")
    return rows


def stack(j):
    s, st = j["strategies"], j["stack"]
    sections = [("feedback press (step + axis plant + loop)", st["feedback_press"]),
                ("feedback hostile loop (counted steps on copied states)", st["feedback_hostile"])]
    for k in ("constant", "feedforward"):
        if k in s:
            sections.append((f"{k}, the deeper of its press and hostile loop", s[k]["stack_bytes"]))
    sections += [("adaptive press", j["adaptive"]["stack"]["press"]),
                 ("adaptive hostile loop", j["adaptive"]["stack"]["hostile"])]
    rows = ["| section | bytes |", "|---|---|"]
    rows += [f"| {name} | {nbytes(n)} |" for name, n in sections]
    peak_name, peak = max(sections, key=lambda x: x[1])
    assert peak == j["stack_bytes"], "the JSON's stack_bytes is not the deepest section"
    ok = peak < GOAL_STACK
    rows.append("")
    rows.append(f"The goal of < 2 KiB is {'met' if ok else '**missed**'}: the peak is the "
                f"{peak_name}, {nbytes(peak)} B, with {nbytes(GOAL_STACK - peak)} B "
                f"{'to spare' if ok else 'too many'}. The painted region is "
                f"{nbytes(st['painted'])} B.")
    return rows


def calibration(j):
    c = j["calibration"]
    return (f"{nbytes(c['ticks_per_1024_instructions'])} ticks, expected "
            f"{nbytes(int(c['expected']))}{str(c['expected'])[len(str(int(c['expected']))):]}")


def nop_check(j):
    return f"{j['calibration']['nop_check_256']}"


def hostile_draws(j):
    h = j["hostile"]
    return f"There are {count(h['inputs'])} of them, with seed `{h['seed']:#018x}`"


# ---- the top-level README's spans ---------------------------------------------------------


def m4f_ratios(j):
    parts = [f"feedback {j['slowest_over_median']}×"]
    parts.append(f"the adaptive strategy {j['adaptive']['slowest_over_median']}×")
    oks = [Decimal(j["slowest_over_median"]) <= 2,
           Decimal(j["adaptive"]["slowest_over_median"]) <= 2]
    verdict = ("both within 2×" if all(oks) else "both over 2×" if not any(oks)
               else "feedback within 2×, the adaptive strategy over" if oks[0]
               else "feedback over 2×, the adaptive strategy within")
    return "on the Cortex-M4F " + ", ".join(parts) + f", {verdict}"


def m4f_adaptive(j):
    a, f, s = j["adaptive"]["instructions"], j["instructions"], j["strategies"]["adaptive"]
    worst = max(s["tick_max"], j["adaptive"]["instructions_worst"])
    return (f"{ratio(a['case1'], f['case1'])}× / {ratio(a['case2'], f['case2'])}× on the "
            f"Cortex-M4F (Case 1 / Case 2; dearest tick {nbytes(worst)} instructions, "
            f"{'within' if worst <= GOAL_WORST else 'over'} the {nbytes(GOAL_WORST)} goal)")


def m4f_press(j):
    s = j["strategies"]
    fb, ad = s["feedback"]["firmware"], s["adaptive"]["firmware"]
    return (f"feedback F_max {fb['f_max_n']} N in {fb['ticks']} ticks, adaptive {ad['f_max_n']} N "
            f"in {ad['ticks']} ticks")


def m4f_counts(j):
    s = j["strategies"]
    return (f"the dearest feedback tick is {s['feedback']['tick_max']} instructions and the "
            f"adaptive one {nbytes(s['adaptive']['tick_max'])} (goal {nbytes(GOAL_WORST)}; the "
            f"worst of {count(j['hostile']['inputs'])} hostile inputs "
            f"{j['instructions_worst']} and "
            f"{j['adaptive']['instructions_worst']}); {nbytes(j['flash_bytes'])} B of flash, "
            f"{nbytes(j['stack_bytes'])} B of peak stack")


EMBEDDED = {"press": press, "feedback": feedback, "others": others, "adaptive": adaptive,
            "kernels": kernels, "flash": flash, "stack": stack, "calibration": calibration,
            "nop-check": nop_check, "hostile-draws": hostile_draws}
TOP = {"m4f-ratios": m4f_ratios, "m4f-adaptive": m4f_adaptive, "m4f-press": m4f_press,
       "m4f-counts": m4f_counts}

SPAN = re.compile(r"<!-- firmware:([a-z0-9-]+) -->(.*?)<!-- /firmware:\1 -->", re.S)
MARK = re.compile(r"<!-- (/?)firmware:([a-z0-9-]+) -->")


def render(text, spans, j, path):
    """text with every span re-rendered; raises ValueError on a marker problem."""
    opened = [m.group(2) for m in MARK.finditer(text) if not m.group(1)]
    closed = [m.group(2) for m in MARK.finditer(text) if m.group(1)]
    if opened != closed or len(set(opened)) != len(opened):
        raise ValueError(f"{path}: unpaired or repeated markers: opened {opened}, closed {closed}")
    unknown = set(opened) - set(spans)
    missing = set(spans) - set(opened)
    if unknown or missing:
        raise ValueError(f"{path}: unknown spans {sorted(unknown)}, missing {sorted(missing)}")

    def one(m):
        name, old = m.group(1), m.group(2)
        out = spans[name](j)
        if isinstance(out, list):  # a block: the markers on their own lines
            if not (old.startswith("\n") and old.endswith("\n")):
                raise ValueError(f"{path}: block {name} must have its markers on their own lines")
            body = "\n" + "\n".join(wrap(out)) + "\n"
        else:
            body = out
        return f"<!-- firmware:{name} -->{body}<!-- /firmware:{name} -->"

    return SPAN.sub(one, text)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true",
                    help="do not write; exit 1 with a diff if a README differs")
    ap.add_argument("json", type=pathlib.Path)
    ap.add_argument("readmes", type=pathlib.Path, nargs="+")
    args = ap.parse_args()
    j = json.loads(args.json.read_text(), parse_float=Decimal)
    if j.get("adaptive") is None:
        sys.exit(f"firmware-readme: {args.json} has no adaptive section (FIRMWARE_FEATURES=none?); "
                 "the READMEs give the default image's figures")
    stale = False
    for path in args.readmes:
        spans = EMBEDDED if path.resolve().parent.name == "embedded" else TOP
        text = path.read_text()
        try:
            new = render(text, spans, j, path)
        except ValueError as e:
            sys.exit(f"firmware-readme: {e}")
        if new == text:
            continue
        if args.check:
            stale = True
            sys.stdout.writelines(difflib.unified_diff(
                text.splitlines(True), new.splitlines(True),
                f"{path} (as written)", f"{path} (from {args.json})"))
        else:
            path.write_text(new)
            print(f"firmware-readme: updated {path}")
    if stale:
        sys.exit(f"firmware-readme: the README figures differ from {args.json}; "
                 f"run scripts/firmware-readme.py {args.json} "
                 + " ".join(map(str, args.readmes)) + " and review the diff")


if __name__ == "__main__":
    main()
