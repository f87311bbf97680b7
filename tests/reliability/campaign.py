#!/usr/bin/python3
"""Reliability campaign for the qpath tools (pathc, pathcheck, pathsim).

Tries to break the tools with mutated inputs, absurd flag values, signals during long writes,
a full file system, read-only and missing folders and concurrent writers, and checks the
acceptance rules of README.md ("Conventions (all tools)", exit codes, output safety):

  * no crash: no death by a signal, no exit 3 / 'internal error', no sanitizer report, no
    'terminate called';
  * no hang (--timeout seconds per run);
  * every rejection (exit 2) is exactly one line on stderr, and names file:line:column when the
    content of an input file is at fault;
  * outputs are never half-written or clobbered: a failed run leaves an existing target as it
    was, a successful one leaves a complete file, no temporary '.NAME.XXXXXX' stays behind;
  * 'nan' / 'inf' never appear as a result in an output or a message;
  * inputs that README.md calls invalid are rejected (exit 2), and the variants it calls valid
    (CRLF line ends, a UTF-8 byte-order mark, ...) give the same result as the original.

Usage: campaign.py --bin DIR [--cases N] [--seed S] [--quick] [--jobs J] [--timeout T]
                   [--work DIR] [--keep]

Standard library only. Deterministic by --seed: the same seed generates the same cases (the
timing of the signal and concurrency tests is random by nature; their delays come from the seed).
Exit status: 0 if no defect was found, 1 otherwise, 2 on a usage error of this script.
Each defect's inputs and command line are kept under WORK/defects/ for reproduction.
"""

import argparse
import collections
import concurrent.futures
import hashlib
import os
import random
import re
import shlex
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
TOOLS = ("pathc", "pathcheck", "pathsim")

CRASH_PATTERNS = [
    "internal error", "AddressSanitizer", "UndefinedBehaviorSanitizer", "LeakSanitizer",
    "ThreadSanitizer", "MemorySanitizer", "runtime error:", "terminate called",
    "Segmentation fault", "Assertion", "core dumped", "std::bad_alloc", "stack overflow",
]
NAN_RE = re.compile(r"(?i)(?<![\w.])[-+]?(?:nan|inf|infinity)(?![\w])")
NAN_BYTES_RE = re.compile(rb"(?i)(?:^|[,\s:\[])[-+]?\.?(?:nan|inf|infinity)(?=$|[,\s\]])", re.M)
TEMP_RE = re.compile(r"^\..+\.[A-Za-z0-9]{6}$")
LOC_RE_TMPL = r"{}:\d+:\d+"
MCAP_MAGIC = b"\x89MCAP0\r\n"

# --------------------------------------------------------------------------------------------
# Cases and their execution
# --------------------------------------------------------------------------------------------


class Case:
    """One run of one tool, in its own folder."""

    def __init__(self, category, tool, args, op, files=None, stdin=None, targets=None,
                 new_outputs=(), expect="any", fault=None, baseline=None, main_output=None,
                 outputs_on_error_ok=False, timeout=None, multi_line_ok=False):
        self.cid = None
        self.category = category
        self.tool = tool
        self.args = list(args)
        self.op = op  # what was done to the input, for the report
        self.files = dict(files or {})  # name -> bytes, written before the run
        self.stdin = stdin
        self.targets = dict(targets or {})  # existing outputs: name -> previous content
        self.new_outputs = list(new_outputs)  # outputs that do not exist before the run
        self.expect = expect  # 'reject' (exit 2), 'same' (as baseline), 'any'
        self.fault = fault  # name of the input file at fault (for file:line:column)
        self.baseline = baseline  # key of the baseline case for 'same'
        self.main_output = main_output
        self.outputs_on_error_ok = outputs_on_error_ok
        self.timeout = timeout
        self.multi_line_ok = multi_line_ok  # interactive sessions: one error per bad line


class Result:
    def __init__(self):
        self.rc = None
        self.timed_out = False
        self.stdout = b""
        self.stderr = b""
        self.elapsed = 0.0


def reset_signals():
    for s in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP, signal.SIGPIPE):
        signal.signal(s, signal.SIG_DFL)


def default_dispositions():
    """Children must start with the default dispositions of SIGINT, SIGTERM and SIGHUP even if
    this script was started with them ignored (nohup, a background job). A handled signal is
    reset to the default by exec, an ignored one is not; so none is left ignored here, which
    spares a preexec_fn (slow: no vfork) for every run. SIGPIPE: subprocess restores it."""
    for s in (signal.SIGTERM, signal.SIGHUP):
        if signal.getsignal(s) == signal.SIG_IGN:
            signal.signal(s, signal.SIG_DFL)
    if signal.getsignal(signal.SIGINT) in (signal.SIG_IGN, signal.SIG_DFL):
        signal.signal(signal.SIGINT, signal.default_int_handler)


def run_process(argv, cwd, stdin=None, timeout=20.0, preexec=None, stdout_path=None,
                stderr_path=None, env=None):
    """Runs argv in cwd; kills its process group on timeout. stdout/stderr go to files outside
    cwd (so that they are not mistaken for the tool's files)."""
    res = Result()
    fd, out_name = tempfile.mkstemp(prefix="out.", dir=CTX.capture_dir)
    os.close(fd)
    fd, err_name = tempfile.mkstemp(prefix="err.", dir=CTX.capture_dir)
    os.close(fd)
    tmp_names = [out_name, err_name]
    out_name = stdout_path or out_name
    err_name = stderr_path or err_name
    start = time.monotonic()
    with open(out_name, "wb") as out, open(err_name, "wb") as err:
        proc = subprocess.Popen(
            argv, cwd=cwd, stdin=subprocess.PIPE if stdin is not None else subprocess.DEVNULL,
            stdout=out, stderr=err, start_new_session=True,
            preexec_fn=preexec, env=env or CTX.env)
        try:
            if stdin is not None:
                try:
                    proc.communicate(stdin, timeout=timeout)
                except BrokenPipeError:
                    pass
            res.rc = proc.wait(timeout=max(0.1, timeout - (time.monotonic() - start)))
        except subprocess.TimeoutExpired:
            res.timed_out = True
            try:
                os.killpg(proc.pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
            res.rc = proc.wait()
    res.elapsed = time.monotonic() - start
    res.stdout = read_capped(out_name, 1 << 20)
    res.stderr = read_capped(err_name, 1 << 20)
    for name in tmp_names:
        os.unlink(name)
    return res


def read_capped(name, cap):
    try:
        with open(name, "rb") as f:
            return f.read(cap)
    except OSError:
        return b""


def read_file(name):
    try:
        with open(name, "rb") as f:
            return f.read()
    except (OSError, IsADirectoryError):
        return None


def temp_leftovers(folder):
    found = []
    for root, dirs, names in os.walk(folder):
        for n in names + dirs:
            if TEMP_RE.match(n):
                found.append(os.path.relpath(os.path.join(root, n), folder))
    return found


def stderr_lines(res):
    text = res.stderr.decode("utf-8", "replace")
    return [line for line in text.split("\n") if line.strip()]


def crash_reason(res):
    if res.timed_out:
        return None
    if res.rc is not None and res.rc < 0:
        return "killed by signal %s" % signal.Signals(-res.rc).name
    if res.rc == 3:
        return "exit 3 (internal error)"
    if res.rc not in (0, 1, 2):
        return "unexpected exit code %d" % res.rc
    text = res.stderr.decode("utf-8", "replace")
    for p in CRASH_PATTERNS:
        if p in text:
            return "stderr contains %r" % p
    return None


def nan_in_message(text):
    stripped = re.sub(r"'[^'\n]*'", "''", text)
    stripped = re.sub(r'"[^"\n]*"', '""', stripped)
    m = NAN_RE.search(stripped)
    if not m:
        return None
    line = stripped[stripped.rfind("\n", 0, m.start()) + 1:]
    return line.split("\n", 1)[0][:200]


def nan_in_output(data):
    if data is None or data.startswith(MCAP_MAGIC):
        return None
    m = NAN_BYTES_RE.search(data)
    if not m:
        return None
    start = data.rfind(b"\n", 0, m.start()) + 1
    end = data.find(b"\n", m.end())
    line = data[start:end if end >= 0 else len(data)]
    lineno = data.count(b"\n", 0, start) + 1
    return "line %d: %s" % (lineno, line[:160].decode("utf-8", "replace"))


def complete_output(name, data):
    """None if data looks like a complete output file, else why not."""
    if data is None:
        return "missing"
    if name.endswith(".mcap"):
        if not (data.startswith(MCAP_MAGIC) and data.endswith(MCAP_MAGIC)):
            return "MCAP without both magic markers (%d bytes)" % len(data)
        return None
    if not data:
        return "empty"
    if not data.endswith(b"\n"):
        return "does not end with a newline (%d bytes)" % len(data)
    if name.endswith(".csv"):
        nl = data.count(b"\n")
        header_end = data.find(b"\n")
        commas = data.count(b",", 0, header_end)
        if data.count(b",") != commas * nl:
            return "rows with different field counts"
    return None


class Defect:
    def __init__(self, case, kind, detail, res=None):
        self.case = case
        self.kind = kind
        self.detail = detail
        self.res = res

    def signature(self):
        norm = re.sub(r"'[^']*'", "'…'", self.detail)
        norm = re.sub(r"\d+(\.\d+)?(e[-+]?\d+)?", "N", norm)
        norm = re.sub(r"(in|out|fit|log|prof|veh|mut|target|a|b)[\w.-]*\.(yaml|csv|mcap)", "F",
                      norm)
        if self.kind in ("invalid input accepted", "valid variant rejected or changed"):
            if self.case.category == "flags" and " " in self.case.op:
                # one signature per kind of value over all flags: "--step '0x10'" -> "'0x10'"
                value = self.case.op.split(" ", 1)[1]
                value = re.sub(r"^component \d+ = ", "", value)
                norm = "flag value " + ("'…'" if value.startswith("'x") else value)
            else:
                norm = self.case.op.split(":")[0]
        if self.kind == "rejection not one line":
            norm = norm.split(":")[0]
        return (self.kind, self.case.tool, self.case.category, norm[:160])


def analyze(case, res, cwd, baselines):
    """Returns the list of defects of one finished run."""
    defects = []
    if res.timed_out:
        defects.append(Defect(case, "hang", "no exit after %.0f s" % res.elapsed, res))
        return defects
    why = crash_reason(res)
    if why:
        defects.append(Defect(case, "crash", why + ": " + first_line(res), res))
    lines = stderr_lines(res)
    if res.rc == 2:
        if len(lines) != 1 and not case.multi_line_ok:
            defects.append(Defect(case, "rejection not one line", describe_lines(lines), res))
        err = error_line(lines)
        if case.fault and err:
            if not re.search(LOC_RE_TMPL.format(re.escape(case.fault)), err):
                defects.append(Defect(case, "rejection without file:line:column",
                                      err[:300], res))
    msg_nan = nan_in_message(res.stderr.decode("utf-8", "replace"))
    if msg_nan:
        defects.append(Defect(case, "nan/inf printed", "stderr: " + msg_nan, res))
    out_nan = nan_in_output(res.stdout)
    if out_nan:
        defects.append(Defect(case, "nan/inf printed", "stdout " + out_nan, res))
    failed = res.rc not in (0, 1)
    for name, previous in case.targets.items():
        now = read_file(os.path.join(cwd, name))
        if failed and not case.outputs_on_error_ok:
            if now != previous:
                defects.append(Defect(case, "clobbered output", "%s changed although the run "
                                      "failed (exit %s)" % (name, res.rc), res))
        elif now != previous:
            bad = complete_output(name, now)
            if bad:
                defects.append(Defect(case, "half-written output", "%s %s" % (name, bad), res))
            n = nan_in_output(now)
            if n:
                defects.append(Defect(case, "nan/inf printed", "%s %s" % (name, n), res))
    for name in case.new_outputs:
        now = read_file(os.path.join(cwd, name))
        if failed and not case.outputs_on_error_ok:
            if now is not None:
                defects.append(Defect(case, "half-written output", "%s created although the "
                                      "run failed (exit %s)" % (name, res.rc), res))
        elif now is not None:
            bad = complete_output(name, now)
            if bad:
                defects.append(Defect(case, "half-written output", "%s %s" % (name, bad), res))
            n = nan_in_output(now)
            if n:
                defects.append(Defect(case, "nan/inf printed", "%s %s" % (name, n), res))
    left = temp_leftovers(cwd)
    if left:
        defects.append(Defect(case, "temp file left", ", ".join(left[:3]), res))
    if case.expect == "reject" and res.rc in (0, 1):
        defects.append(Defect(case, "invalid input accepted", "exit %d for %s" % (
            res.rc, case.op), res))
    if case.expect == "same" and case.baseline in baselines and not why:
        base_rc, base_out = baselines[case.baseline]
        if res.rc != base_rc:
            defects.append(Defect(case, "valid variant rejected or changed",
                                  "exit %s (original: %s): %s" % (res.rc, base_rc,
                                                                  first_line(res)), res))
        elif case.main_output:
            now = read_file(os.path.join(cwd, case.main_output))
            if digest(now) != base_out:
                defects.append(Defect(case, "valid variant rejected or changed",
                                      "%s differs from the original's" % case.main_output, res))
    return defects


def error_line(lines):
    """The line of a rejection that carries the error (the last one that says so)."""
    for line in reversed(lines):
        if ": error:" in line or line.startswith("error:"):
            return line
    return lines[0] if lines else None


def describe_lines(lines):
    """Why stderr of a rejection is not exactly one line, as 'subkind: text'."""
    if not lines:
        return "no message at all"
    err = error_line(lines)
    if len(lines) == 2 and lines[1].startswith("Run with --help"):
        return "usage hint appended: %s | %s" % (lines[0][:200], lines[1])
    if lines[-1] == err and all(": error:" not in l for l in lines[:-1]):
        return "report printed before the error (%d lines): %s | ... | %s" % (
            len(lines), lines[0][:120], err[:200])
    errors = [l for l in lines if ": error:" in l or l.startswith("error:")]
    if len(errors) > 1:
        return "several error lines (%d): %s" % (len(errors), " | ".join(errors[:3])[:300])
    return "%d lines: %s" % (len(lines), " | ".join(lines[:3])[:300])


def first_line(res):
    lines = stderr_lines(res)
    return lines[0][:240] if lines else "(no message)"


def digest(data):
    return None if data is None else hashlib.sha256(data).hexdigest()


class Context:
    pass


CTX = Context()


def execute(case, baselines, keep_baseline=None):
    cwd = os.path.join(CTX.cases_dir, "c%05d" % case.cid)
    os.makedirs(cwd)
    for name, data in case.files.items():
        path = os.path.join(cwd, name)
        os.makedirs(os.path.dirname(path), exist_ok=True)
        with open(path, "wb") as f:
            f.write(data)
    for name, data in case.targets.items():
        with open(os.path.join(cwd, name), "wb") as f:
            f.write(data)
    argv = [os.path.join(CTX.bin, case.tool)] + case.args
    res = run_process(argv, cwd, stdin=case.stdin, timeout=case.timeout or CTX.timeout)
    if keep_baseline is not None:
        out = read_file(os.path.join(cwd, case.main_output)) if case.main_output else None
        baselines[keep_baseline] = (res.rc, digest(out))
    defects = analyze(case, res, cwd, baselines)
    if defects:
        save_repro(case, res, cwd, defects)
    shutil.rmtree(cwd, ignore_errors=True)
    return case, res, defects


REPRO_LOCK = threading.Lock()
REPRO_COUNT = collections.Counter()


def save_repro(case, res, cwd, defects):
    sig = defects[0].signature()
    with REPRO_LOCK:
        REPRO_COUNT[sig] += 1
        if REPRO_COUNT[sig] > 3:
            return
        dest = os.path.join(CTX.defects_dir, "c%05d" % case.cid)
    os.makedirs(dest, exist_ok=True)
    for name, data in case.files.items():
        path = os.path.join(dest, name)
        os.makedirs(os.path.dirname(path), exist_ok=True)
        with open(path, "wb") as f:
            f.write(data)
    for name, data in case.targets.items():
        with open(os.path.join(dest, name + ".before"), "wb") as f:
            f.write(data)
    if case.stdin is not None:
        with open(os.path.join(dest, "stdin.bin"), "wb") as f:
            f.write(case.stdin)
    cmd = command_line(case)
    with open(os.path.join(dest, "README.txt"), "w") as f:
        f.write("category: %s\nmutation: %s\ncommand (in this folder): %s\nexit: %s\n" % (
            case.category, case.op, cmd, res.rc))
        for d in defects:
            f.write("defect: %s: %s\n" % (d.kind, d.detail))
        f.write("stderr:\n%s\n" % res.stderr.decode("utf-8", "replace")[:4000])


def command_line(case):
    args = [shlex.quote(a) if len(a) < 80 else shlex.quote(a[:40]) + "...(%d chars)" % len(a)
            for a in case.args]
    cmd = os.path.join(CTX.bin, case.tool) + " " + " ".join(args)
    if case.stdin is not None:
        cmd += " < stdin.bin"
    return cmd


# --------------------------------------------------------------------------------------------
# Mutations
# --------------------------------------------------------------------------------------------

YAML_NUM_RE = re.compile(rb"(?<![\w.])-?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?(?![\w.])")

# (replacement, always invalid?)
YAML_NUMBERS = [
    (b"nan", True), (b"NaN", True), (b".nan", True), (b".NaN", True), (b"inf", True),
    (b"-inf", True), (b".inf", True), (b"-.inf", True), (b"+.inf", True), (b"1e309", True),
    (b"-1e309", True), (b"abc", True), (b"[]", True), (b"{}", True), (b"1e308", False),
    (b"-1e308", False), (b"-0", False), (b"0", False), (b"-1", False), (b"-5", False),
    (b"1e30", False), (b"123456789012345678901234567890", False), (b"1e-300", False),
    (b"5e-324", False), (b"0x10", False), (b"1e6", False), (b"1e5", False), (b"'5'", False),
    (b"~", False), (b"1_000", False), (b"0o17", False), (b"+12", False), (b"1e+2", False),
]


def yaml_number_spans(data):
    spans = []
    offset = 0
    for line in data.split(b"\n"):
        code = line.split(b"#", 1)[0]
        if not code.lstrip().startswith(b"name:"):
            for m in YAML_NUM_RE.finditer(code):
                spans.append((offset + m.start(), offset + m.end()))
        offset += len(line) + 1
    return spans


def split_lines(data):
    return data.split(b"\n")


def byte_flip(rng, data):
    if not data:
        return b"\x00", "byte-flip: insert NUL into empty"
    b = bytearray(data)
    n = rng.randint(1, 3)
    what = []
    for _ in range(n):
        i = rng.randrange(len(b))
        kind = rng.choice(["bit", "byte", "insert", "delete", "nul"])
        if kind == "bit":
            b[i] ^= 1 << rng.randrange(8)
        elif kind == "byte":
            b[i] = rng.randrange(256)
        elif kind == "insert":
            b.insert(i, rng.choice(b"\x00\xff:{}[]-,#&*!|>'\"\t\r\n %@`"))
        elif kind == "delete" and len(b) > 1:
            del b[i]
        else:
            b[i] = 0
        what.append("%s@%d" % (kind, i))
    return bytes(b), "byte-flip: " + ",".join(what)


# Variants README.md calls valid for every text input (other line ends, a UTF-8 byte-order
# mark, no final newline): each must give the same result as the original.
LINE_END_VARIANTS = ("crlf", "bom", "bom-crlf", "no-final-newline")


def line_end_variant(op, data):
    """The LINE_END_VARIANTS op of data, as (mutated bytes, description, expectation)."""
    if op == "crlf":
        return data.replace(b"\n", b"\r\n"), "crlf", "same"
    if op == "bom":
        return b"\xef\xbb\xbf" + data, "bom", "same"
    if op == "bom-crlf":
        return b"\xef\xbb\xbf" + data.replace(b"\n", b"\r\n"), "bom-crlf", "same"
    return data.rstrip(b"\n"), "no-final-newline", "same"


def mutate_yaml(rng, data, kind_of_file):
    """Returns (mutated bytes, op, expect) for a script or a vehicle file."""
    ops = ["truncate", "flip", "delete-line", "dup-line", "swap-lines", "number", "number",
           "number", "numbers", "crlf", "bom", "bom-crlf", "cr-only", "empty", "blank",
           "comment-only", "unknown-key", "tab-indent", "long-value", "deep-nesting",
           "alias", "no-final-newline", "nul-tail"]
    ops += ["one-command", "many-commands"] if kind_of_file == "script" else ["one-key",
                                                                             "drop-key"]
    op = rng.choice(ops)
    lines = split_lines(data)
    if op == "truncate":
        k = rng.randrange(len(data))
        return data[:k], "truncate: at byte %d of %d" % (k, len(data)), "reject" if k == 0 \
            else "any"
    if op == "flip":
        m, what = byte_flip(rng, data)
        return m, what, "any"
    if op == "delete-line":
        i = rng.randrange(len(lines))
        return b"\n".join(lines[:i] + lines[i + 1:]), "delete-line: %d" % (i + 1), "any"
    if op == "dup-line":
        i = rng.randrange(len(lines))
        return b"\n".join(lines[:i + 1] + lines[i:]), "dup-line: %d" % (i + 1), "any"
    if op == "swap-lines":
        i = rng.randrange(max(1, len(lines) - 1))
        l2 = list(lines)
        if i + 1 < len(l2):
            l2[i], l2[i + 1] = l2[i + 1], l2[i]
        return b"\n".join(l2), "swap-lines: %d,%d" % (i + 1, i + 2), "any"
    if op in ("number", "numbers"):
        spans = yaml_number_spans(data)
        if not spans:
            return data, "number: none", "same"
        count = 1 if op == "number" else rng.randint(2, 4)
        chosen = sorted(rng.sample(spans, min(count, len(spans))), reverse=True)
        m = data
        expect = "any"
        what = []
        for (a, b) in chosen:
            rep, invalid = rng.choice(YAML_NUMBERS)
            if invalid:
                expect = "reject"
            line = data.count(b"\n", 0, a) + 1
            what.append("line %d %s -> %s" % (line, data[a:b].decode(), rep.decode()))
            m = m[:a] + rep + m[b:]
        return m, "number: " + "; ".join(what), expect
    if op in LINE_END_VARIANTS:
        return line_end_variant(op, data)
    if op == "cr-only":
        return data.replace(b"\n", b"\r"), "cr-only line ends", "any"
    if op == "empty":
        return b"", "empty file", "reject"
    if op == "blank":
        return b"  \n\n\t\n", "whitespace only", "reject"
    if op == "comment-only":
        return b"# nothing here\n", "comment only", "reject"
    if op == "unknown-key":
        return data.rstrip(b"\n") + b"\nbogus_key_m: 1\n", "unknown-key at the end", "reject"
    if op == "tab-indent":
        return data.replace(b"\n  ", b"\n\t", 1), "tab-indent: first indented line", "any"
    if op == "long-value":
        spans = yaml_number_spans(data)
        a, b = rng.choice(spans)
        rep = rng.choice([b"1" * 100000, b"0." + b"0" * 100000 + b"1", b"x" * 200000])
        return data[:a] + rep + data[b:], "long-value: %d chars at byte %d" % (len(rep), a), \
            "any"
    if op == "deep-nesting":
        spans = yaml_number_spans(data)
        a, b = rng.choice(spans)
        n = rng.choice([200, 5000, 100000])
        rep = b"[" * n + b"1" + b"]" * n
        return data[:a] + rep + data[b:], "deep-nesting: %d levels" % n, "reject"
    if op == "alias":
        spans = yaml_number_spans(data)
        a, b = rng.choice(spans)
        m = b"x: &a [1, 2]\n" + data[:a] + b"*a" + data[b:]
        return m, "alias: a list alias where a number was", "reject"
    if op == "nul-tail":
        return data + b"\x00\x00\x00", "NUL bytes at the end", "any"
    if op == "one-command":
        i = next((k for k, l in enumerate(lines) if l.strip().startswith(b"- ")), None)
        if i is None:
            return data, "one-command: none", "same"
        return b"\n".join(lines[:i + 1]) + b"\n", "one-command", "any"
    if op == "many-commands":
        i = next((k for k, l in enumerate(lines) if l.strip().startswith(b"- ")), None)
        n = rng.choice([100, 2000])
        return b"\n".join(lines[:i] + [lines[i]] * n + lines[i:]), "many-commands: +%d" % n, \
            "any"
    if op == "one-key":
        keys = [k for k, l in enumerate(lines) if re.match(rb"^[a-zA-Z_]", l)]
        i = keys[1] if len(keys) > 1 else keys[0]
        return lines[i] + b"\n", "one-key: only line %d" % (i + 1), "reject"
    if op == "drop-key":
        keys = [k for k, l in enumerate(lines) if re.match(rb"^\s*[a-zA-Z_]\w*:\s*[-\d.]", l)]
        i = rng.choice(keys)
        return b"\n".join(lines[:i] + lines[i + 1:]), "drop-key: line %d %s" % (
            i + 1, lines[i].split(b":")[0].strip().decode()), "reject"
    raise AssertionError(op)


PATH_COLUMNS = ["l_m", "x_m", "y_m", "z_m", "qw", "qx", "qy", "qz", "tx", "ty", "tz", "n1x",
                "n1y", "n1z", "n2x", "n2y", "n2z", "k1_1pm", "k2_1pm", "dk1_1pm2", "dk2_1pm2",
                "ddk1_1pm3", "ddk2_1pm3", "command"]
DERIVED = set(range(8, 17))
CHECKED = {0, 1, 2, 3, 4, 5, 6, 7, 23}  # validated by the reader (sampling, unit q, index)
BAD_FIELDS = ["nan", "NaN", "-nan", "inf", "-inf", "Infinity", "1e309", "-1e309", "", "abc",
              "1e", "0x1p-3", "1..2", "--1", "1e5e5", "nan(0x1)", "1 2"]
HUGE_FIELDS = ["1e308", "-1e308", "1e30", "-1.7976931348623157e308"]
ODD_FIELDS = ["-0", "5e-324", "1e-300", " 0.5", "+0.5", "0.50000000000000000001"]


def parse_csv(data):
    lines = data.decode("utf-8").split("\n")
    if lines and lines[-1] == "":
        lines.pop()
    return lines[0].split(","), [l.split(",") for l in lines[1:]]


def join_csv(header, rows, eol="\n"):
    return (eol.join([",".join(header)] + [",".join(r) for r in rows]) + eol).encode()


def mutate_path_csv(rng, data):
    header, rows = parse_csv(data)
    n = len(rows)
    op = rng.choice(["truncate", "truncate", "bad-field", "bad-field", "bad-field", "huge-field",
                     "odd-field", "lm-swap", "lm-repeat", "lm-back", "lm-half", "row-swap",
                     "reverse", "drop-column", "drop-header-name", "drop-field", "extra-column",
                     "extra-field", "dup-column", "rename-column", "reorder-columns", "crlf",
                     "bom", "bom-crlf", "no-final-newline", "blank-lines", "header-only",
                     "one-row", "two-rows", "empty", "only-newlines", "delete-row",
                     "delete-last-row", "delete-first-row", "dup-row", "flip", "position-jump",
                     "quat-nonunit", "command-bad", "command-down", "lm-offset", "lm-scale",
                     "quoted-header", "spaces", "long-field", "cr-only", "mixed-eol"])
    if op == "truncate":
        k = rng.randrange(len(data))
        cut = data[:k]
        if k == 0:
            return cut, "truncate: at byte 0", "reject"
        line_start = cut.rfind(b"\n") + 1
        partial = cut[line_start:]
        full_end = data.find(b"\n", line_start)
        full = data[line_start:full_end if full_end >= 0 else len(data)]
        rows_left = cut[:line_start].count(b"\n") - 1 + (1 if partial == full and partial else 0)
        if partial and partial != full:
            expect = "reject"
        elif rows_left < 2:
            expect = "reject"
        else:
            expect = "any"
        return cut, "truncate: at byte %d of %d" % (k, len(data)), expect
    r = rng.randrange(n)
    c = rng.randrange(len(header))
    rows2 = [list(x) for x in rows]
    if op == "bad-field":
        v = rng.choice(BAD_FIELDS)
        rows2[r][c] = v
        return join_csv(header, rows2), "bad-field: row %d %s=%r" % (r + 2, header[c], v), \
            "reject"
    if op == "huge-field":
        v = rng.choice(HUGE_FIELDS)
        rows2[r][c] = v
        return join_csv(header, rows2), "huge-field: row %d %s=%s" % (r + 2, header[c], v), \
            "reject" if c in CHECKED else "any"
    if op == "odd-field":
        v = rng.choice(ODD_FIELDS)
        rows2[r][c] = v
        return join_csv(header, rows2), "odd-field: row %d %s=%r" % (r + 2, header[c], v), "any"
    i = rng.randrange(1, n - 2)
    if op == "lm-swap":
        rows2[i][0], rows2[i + 1][0] = rows2[i + 1][0], rows2[i][0]
        return join_csv(header, rows2), "lm-swap: rows %d,%d" % (i + 2, i + 3), "reject"
    if op == "lm-repeat":
        rows2[i][0] = rows2[i - 1][0]
        return join_csv(header, rows2), "lm-repeat: row %d" % (i + 2), "reject"
    if op == "lm-back":
        rows2[i][0] = repr(float(rows2[i - 1][0]) - 0.05)
        return join_csv(header, rows2), "lm-back: row %d" % (i + 2), "reject"
    if op == "lm-half":
        rows2[i][0] = repr((float(rows2[i - 1][0]) + float(rows2[i][0])) / 2)
        return join_csv(header, rows2), "lm-half: row %d" % (i + 2), "reject"
    if op == "row-swap":
        rows2[i], rows2[i + 1] = rows2[i + 1], rows2[i]
        return join_csv(header, rows2), "row-swap: rows %d,%d" % (i + 2, i + 3), "reject"
    if op == "reverse":
        return join_csv(header, rows2[::-1]), "reverse rows", "reject"
    if op == "drop-column":
        h = header[:c] + header[c + 1:]
        rr = [x[:c] + x[c + 1:] for x in rows2]
        return join_csv(h, rr), "drop-column: %s" % header[c], "same" if c in DERIVED \
            else "reject"
    if op == "drop-header-name":
        return join_csv(header[:c] + header[c + 1:], rows2), "drop-header-name: %s" % \
            header[c], "reject"
    if op == "drop-field":
        rows2[r] = rows2[r][:c] + rows2[r][c + 1:]
        return join_csv(header, rows2), "drop-field: row %d %s" % (r + 2, header[c]), "reject"
    if op == "extra-column":
        h = header[:c] + ["extra_m"] + header[c:]
        rr = [x[:c] + ["0"] + x[c:] for x in rows2]
        return join_csv(h, rr), "extra-column: before %s" % header[c], "same"
    if op == "extra-field":
        rows2[r] = rows2[r] + ["0"]
        return join_csv(header, rows2), "extra-field: row %d" % (r + 2), "reject"
    if op == "dup-column":
        h = header + [header[c]]
        rr = [x + [x[c]] for x in rows2]
        return join_csv(h, rr), "dup-column: %s" % header[c], "reject"
    if op == "rename-column":
        new = rng.choice([header[c].upper(), header[c] + " ", " " + header[c], header[c] + "x"])
        h = list(header)
        h[c] = new
        return join_csv(h, rows2), "rename-column: %s -> %r" % (header[c], new), \
            "same" if c in DERIVED else "reject"
    if op == "reorder-columns":
        perm = list(range(len(header)))
        rng.shuffle(perm)
        return join_csv([header[p] for p in perm], [[x[p] for p in perm] for x in rows2]), \
            "reorder-columns", "same"
    if op in LINE_END_VARIANTS:
        return line_end_variant(op, data)
    if op == "blank-lines":
        lines = data.split(b"\n")
        lines.insert(i + 1, b"")
        return b"\n".join(lines) + b"\n\n", "blank-lines: after line %d and at the end" % (
            i + 1), "same"
    if op == "header-only":
        return (",".join(header) + "\n").encode(), "header-only", "reject"
    if op == "one-row":
        return join_csv(header, rows2[:1]), "one-row", "reject"
    if op == "two-rows":
        return join_csv(header, rows2[:2]), "two-rows", "any"
    if op == "empty":
        return b"", "empty file", "reject"
    if op == "only-newlines":
        return b"\n\n\n", "only newlines", "reject"
    if op == "delete-row":
        return join_csv(header, rows2[:i] + rows2[i + 1:]), "delete-row: %d" % (i + 2), "reject"
    if op == "delete-last-row":
        return join_csv(header, rows2[:-1]), "delete-last-row", "any"
    if op == "delete-first-row":
        return join_csv(header, rows2[1:]), "delete-first-row", "reject"
    if op == "dup-row":
        return join_csv(header, rows2[:i + 1] + rows2[i:]), "dup-row: %d" % (i + 2), "reject"
    if op == "flip":
        m, what = byte_flip(rng, data)
        return m, what, "any"
    if op == "position-jump":
        rows2[i][1] = repr(float(rows2[i][1]) + 1.0)
        return join_csv(header, rows2), "position-jump: row %d x_m += 1" % (i + 2), "reject"
    if op == "quat-nonunit":
        rows2[i][4] = repr(float(rows2[i][4]) * 1.01 + 0.01)
        return join_csv(header, rows2), "quat-nonunit: row %d" % (i + 2), "reject"
    if op == "command-bad":
        v = rng.choice(["1.5", "-1", "1e7", "0.5"])
        rows2[i][23] = v
        return join_csv(header, rows2), "command-bad: row %d command=%s" % (i + 2, v), "reject"
    if op == "command-down":
        last = int(rows2[-1][23])
        if last == 0:
            rows2[i][23] = "1"
            return join_csv(header, rows2), "command-up-then-down: row %d" % (i + 2), "reject"
        rows2[-1][23] = str(last - 1) if int(rows2[-2][23]) == last else rows2[-1][23]
        rows2[n // 2][23] = str(last + 1)
        return join_csv(header, rows2), "command-down: row %d" % (n // 2 + 2), "reject"
    if op == "lm-offset":
        for x in rows2:
            x[0] = repr(float(x[0]) + 1.0)
        return join_csv(header, rows2), "lm-offset: +1 m", "reject"
    if op == "lm-scale":
        for x in rows2:
            x[0] = repr(float(x[0]) * 1.5)
        return join_csv(header, rows2), "lm-scale: x1.5", "any"
    if op == "quoted-header":
        return join_csv(['"%s"' % h for h in header], rows2), "quoted-header", "any"
    if op == "spaces":
        rows2[r] = [" " + x for x in rows2[r]]
        return join_csv(header, rows2), "spaces: row %d" % (r + 2), "any"
    if op == "long-field":
        rows2[r][c] = "1" * 1000000
        return join_csv(header, rows2), "long-field: row %d %s" % (r + 2, header[c]), "reject"
    if op == "cr-only":
        return data.replace(b"\n", b"\r"), "cr-only line ends", "any"
    if op == "mixed-eol":
        lines = data.split(b"\n")
        m = b"".join(l + (b"\r\n" if k % 2 else b"\n") for k, l in enumerate(lines[:-1]))
        return m, "mixed-eol: CRLF every other line", "same"
    raise AssertionError(op)


def mutate_profile_csv(rng, data):
    header, rows = parse_csv(data)
    n = len(rows)
    op = rng.choice(["truncate", "truncate", "bad-speed", "bad-speed", "bad-l", "neg-speed",
                     "huge-speed", "odd-speed", "lm-swap", "lm-repeat", "reverse",
                     "drop-column", "extra-column", "reorder-columns", "dup-column", "crlf",
                     "bom", "bom-crlf", "no-final-newline", "header-only", "one-row", "empty",
                     "zero-speeds", "drop-field", "extra-field", "beyond-path", "negative-l",
                     "flip", "dup-row", "sparse", "long-field", "rename-column"])
    rows2 = [list(x) for x in rows]
    i = rng.randrange(1, n - 1)
    vcol = header.index("speed_mps")
    lcol = header.index("l_m")
    if op == "truncate":
        k = rng.randrange(len(data))
        cut = data[:k]
        partial = cut[cut.rfind(b"\n") + 1:]
        expect = "reject" if k == 0 or (partial and b"," not in partial) else "any"
        if cut.count(b"\n") == 0:
            expect = "reject"
        return cut, "truncate: at byte %d of %d" % (k, len(data)), expect
    if op == "bad-speed":
        v = rng.choice(BAD_FIELDS)
        rows2[i][vcol] = v
        return join_csv(header, rows2), "bad-speed: row %d %r" % (i + 2, v), "reject"
    if op == "bad-l":
        v = rng.choice(BAD_FIELDS)
        rows2[i][lcol] = v
        return join_csv(header, rows2), "bad-l: row %d %r" % (i + 2, v), "reject"
    if op == "neg-speed":
        v = rng.choice(["-1", "-1e-300", "-1e308", "-5e-324"])
        rows2[i][vcol] = v
        return join_csv(header, rows2), "neg-speed: row %d %s" % (i + 2, v), "reject"
    if op == "huge-speed":
        v = rng.choice(["1e308", "1000.0001", "1e30", "1.7976931348623157e308"])
        rows2[i][vcol] = v
        return join_csv(header, rows2), "huge-speed: row %d %s" % (i + 2, v), "reject"
    if op == "odd-speed":
        v = rng.choice(["-0", "0", "5e-324", "1e-300", "1000"])
        rows2[i][vcol] = v
        return join_csv(header, rows2), "odd-speed: row %d %s" % (i + 2, v), "any"
    if op == "lm-swap":
        rows2[i][lcol], rows2[i + 1][lcol] = rows2[i + 1][lcol], rows2[i][lcol]
        return join_csv(header, rows2), "lm-swap: rows %d,%d" % (i + 2, i + 3), "reject"
    if op == "lm-repeat":
        rows2[i][lcol] = rows2[i - 1][lcol]
        return join_csv(header, rows2), "lm-repeat: row %d" % (i + 2), "reject"
    if op == "reverse":
        return join_csv(header, rows2[::-1]), "reverse rows", "reject"
    if op == "drop-column":
        c = rng.randrange(2)
        return join_csv(header[:c] + header[c + 1:], [x[:c] + x[c + 1:] for x in rows2]), \
            "drop-column: %s" % header[c], "reject"
    if op == "extra-column":
        c = rng.randrange(3)
        return join_csv(header[:c] + ["note"] + header[c:],
                        [x[:c] + ["1"] + x[c:] for x in rows2]), "extra-column", "same"
    if op == "reorder-columns":
        return join_csv(header[::-1], [x[::-1] for x in rows2]), "reorder-columns", "same"
    if op == "dup-column":
        c = rng.randrange(2)
        return join_csv(header + [header[c]], [x + [x[c]] for x in rows2]), \
            "dup-column: %s" % header[c], "any"
    if op in LINE_END_VARIANTS:
        return line_end_variant(op, data)
    if op == "header-only":
        return (",".join(header) + "\n").encode(), "header-only", "reject"
    if op == "one-row":
        return join_csv(header, rows2[:1]), "one-row", "any"
    if op == "empty":
        return b"", "empty file", "reject"
    if op == "zero-speeds":
        for x in rows2:
            x[vcol] = "0"
        return join_csv(header, rows2), "zero-speeds", "any"
    if op == "drop-field":
        rows2[i] = rows2[i][:1]
        return join_csv(header, rows2), "drop-field: row %d" % (i + 2), "reject"
    if op == "extra-field":
        rows2[i].append("3")
        return join_csv(header, rows2), "extra-field: row %d" % (i + 2), "reject"
    if op == "beyond-path":
        rows2.append([repr(float(rows2[-1][lcol]) + 1e6), "5"] if lcol == 0 else
                     ["5", repr(float(rows2[-1][lcol]) + 1e6)])
        return join_csv(header, rows2), "beyond-path: a row 1e6 m past the end", "any"
    if op == "negative-l":
        for x in rows2:
            x[lcol] = repr(float(x[lcol]) - 50.0)
        return join_csv(header, rows2), "negative-l: l_m - 50", "any"
    if op == "flip":
        m, what = byte_flip(rng, data)
        return m, what, "any"
    if op == "dup-row":
        return join_csv(header, rows2[:i + 1] + rows2[i:]), "dup-row: %d" % (i + 2), "reject"
    if op == "sparse":
        keep = sorted(rng.sample(range(n), min(n, rng.randint(2, 5))))
        return join_csv(header, [rows2[k] for k in keep]), "sparse: %d rows" % len(keep), "any"
    if op == "long-field":
        rows2[i][vcol] = "1" * 1000000
        return join_csv(header, rows2), "long-field: row %d" % (i + 2), "reject"
    if op == "rename-column":
        h = list(header)
        h[vcol] = "speed_kph"
        return join_csv(h, rows2), "rename-column: speed_mps -> speed_kph", "reject"
    raise AssertionError(op)


# --------------------------------------------------------------------------------------------
# Case generators
# --------------------------------------------------------------------------------------------

def sentinel(tag):
    return ("SENTINEL: previous content of %s, must survive a failed run\n" % tag).encode()


def baseline_case(tool, args, what, files):
    """An unmutated input that must succeed and write out.csv over its sentinel."""
    return Case("baseline", tool, args, what, files=files,
                targets={"out.csv": sentinel("out.csv")}, main_output="out.csv")


def script_cases(rng, n):
    sources = sorted(f for f in os.listdir(os.path.join(REPO, "paths")) if f.endswith(".yaml"))
    cases = []
    for k in range(n):
        src = sources[k % len(sources)]
        data = read_file(os.path.join(REPO, "paths", src))
        mutated, op, expect = mutate_yaml(rng, data, "script")
        use_stdin = rng.random() < 0.1
        name = "in.yaml"
        inp = "-" if use_stdin else name
        fault = "<stdin>" if use_stdin else name
        variant = rng.random()
        if variant < 0.6:
            tool = "pathc"
            args = [inp, "--max-samples", "300000", "-o", "out.csv"]
            key = ("script-pathc", src)
        elif variant < 0.75:
            tool = "pathc"
            args = [inp, "--step", "0.1", "--max-samples", "300000", "--speed", "6",
                    "--fitted", "fit.yaml", "-o", "out.csv", "-q"]
            key = ("script-fit", src)
        else:
            tool = "pathcheck"
            args = [inp, "--step", "0.5", "--speed", "5", "-o", "out.csv"]
            key = ("script-pathcheck", src)
        targets = {"out.csv": sentinel("out.csv")}
        if "--fitted" in args:
            targets["fit.yaml"] = sentinel("fit.yaml")
        cases.append(Case("script", tool, args, "%s: %s" % (src, op),
                          files={} if use_stdin else {name: mutated},
                          stdin=mutated if use_stdin else None, targets=targets, expect=expect,
                          fault=fault, baseline=key, main_output="out.csv"))
    return cases


def script_baselines():
    out = []
    for src in sorted(f for f in os.listdir(os.path.join(REPO, "paths")) if f.endswith(".yaml")):
        data = read_file(os.path.join(REPO, "paths", src))
        for key, tool, args in [
                (("script-pathc", src), "pathc", ["in.yaml", "--max-samples", "300000", "-o",
                                                  "out.csv"]),
                (("script-fit", src), "pathc", ["in.yaml", "--step", "0.1", "--max-samples",
                                                "300000", "--speed", "6", "--fitted",
                                                "fit.yaml", "-o", "out.csv", "-q"]),
                (("script-pathcheck", src), "pathcheck", ["in.yaml", "--step", "0.5", "--speed",
                                                          "5", "-o", "out.csv"])]:
            out.append((key, baseline_case(tool, args, "original " + src, {"in.yaml": data})))
    return out


def vehicle_cases(rng, n):
    sources = sorted(f for f in os.listdir(os.path.join(REPO, "share", "vehicles"))
                     if f.endswith(".yaml"))
    cases = []
    for k in range(n):
        src = sources[k % len(sources)]
        data = read_file(os.path.join(REPO, "share", "vehicles", src))
        mutated, op, expect = mutate_yaml(rng, data, "vehicle")
        use_stdin = rng.random() < 0.1
        vname = "veh.yaml"
        vin = "-" if use_stdin else vname
        fault = "<stdin>" if use_stdin else vname
        files = {"rt.csv": CTX.rt_csv}
        if not use_stdin:
            files[vname] = mutated
        variant = rng.random()
        if variant < 0.4:
            tool, args, key = "pathcheck", ["rt.csv", "--vehicle", vin, "--speed", "5", "-o",
                                            "out.csv"], ("veh-pathcheck", src)
        elif variant < 0.5:
            tool, args, key = "pathcheck", ["rt.csv", "--vehicle", vin, "--vmax"], \
                ("veh-vmax", src)
        elif variant < 0.9:
            tool, args, key = "pathsim", ["rt.csv", "--vehicle", vin, "--duration", "2", "-o",
                                          "out.csv"], ("veh-pathsim", src)
        else:
            tool = "pathc"
            files["in.yaml"] = read_file(os.path.join(REPO, "paths", "circle.yaml"))
            args, key = ["in.yaml", "--step", "0.1", "--vehicle", vin, "--speed", "5", "-o",
                         "out.csv", "-q"], ("veh-fit", src)
        cases.append(Case("vehicle", tool, args, "%s: %s" % (src, op), files=files,
                          stdin=mutated if use_stdin else None,
                          targets={"out.csv": sentinel("out.csv")}, expect=expect, fault=fault,
                          baseline=key, main_output="out.csv"))
    return cases


def vehicle_baselines():
    out = []
    for src in sorted(os.listdir(os.path.join(REPO, "share", "vehicles"))):
        if not src.endswith(".yaml"):
            continue
        data = read_file(os.path.join(REPO, "share", "vehicles", src))
        files = {"rt.csv": CTX.rt_csv, "veh.yaml": data,
                 "in.yaml": read_file(os.path.join(REPO, "paths", "circle.yaml"))}
        for key, tool, args in [
                (("veh-pathcheck", src), "pathcheck", ["rt.csv", "--vehicle", "veh.yaml",
                                                       "--speed", "5", "-o", "out.csv"]),
                (("veh-vmax", src), "pathcheck", ["rt.csv", "--vehicle", "veh.yaml", "--vmax"]),
                (("veh-pathsim", src), "pathsim", ["rt.csv", "--vehicle", "veh.yaml",
                                                   "--duration", "2", "-o", "out.csv"]),
                (("veh-fit", src), "pathc", ["in.yaml", "--step", "0.1", "--vehicle", "veh.yaml",
                                             "--speed", "5", "-o", "out.csv", "-q"])]:
            out.append((key, baseline_case(tool, args, "original " + src, files)))
    return out


def path_csv_cases(rng, n):
    sources = [("race_track", CTX.rt_csv), ("mixed_3d", CTX.m3_csv)]
    cases = []
    for k in range(n):
        src, data = sources[k % 2]
        mutated, op, expect = mutate_path_csv(rng, data)
        use_stdin = rng.random() < 0.1
        name = "path.csv"
        inp = "-" if use_stdin else name
        fault = "<stdin>" if use_stdin else name
        if rng.random() < 0.5:
            tool, args, key = "pathcheck", [inp, "--speed", "5", "-o", "out.csv"], \
                ("csv-pathcheck", src)
        else:
            tool, args, key = "pathsim", [inp, "--duration", "2", "-o", "out.csv"], \
                ("csv-pathsim", src)
        cases.append(Case("path-csv", tool, args, "%s: %s" % (src, op),
                          files={} if use_stdin else {name: mutated},
                          stdin=mutated if use_stdin else None,
                          targets={"out.csv": sentinel("out.csv")}, expect=expect, fault=fault,
                          baseline=key, main_output="out.csv"))
    return cases


def path_csv_baselines():
    out = []
    for src, data in [("race_track", CTX.rt_csv), ("mixed_3d", CTX.m3_csv)]:
        for key, tool, args in [
                (("csv-pathcheck", src), "pathcheck", ["path.csv", "--speed", "5", "-o",
                                                       "out.csv"]),
                (("csv-pathsim", src), "pathsim", ["path.csv", "--duration", "2", "-o",
                                                   "out.csv"])]:
            out.append((key, baseline_case(tool, args, "original " + src, {"path.csv": data})))
    return out


def profile_cases(rng, n):
    cases = []
    for k in range(n):
        mutated, op, expect = mutate_profile_csv(rng, CTX.profile_csv)
        use_stdin = rng.random() < 0.1
        name = "prof.csv"
        inp = "-" if use_stdin else name
        fault = "<stdin>" if use_stdin else name
        files = {"rt.csv": CTX.rt_csv}
        if not use_stdin:
            files[name] = mutated
        if rng.random() < 0.5:
            tool, args, key = "pathcheck", ["rt.csv", "--profile-in", inp, "-o", "out.csv"], \
                "prof-pathcheck"
        else:
            tool, args, key = "pathsim", ["rt.csv", "--profile-in", inp, "--duration", "2",
                                          "-o", "out.csv"], "prof-pathsim"
        cases.append(Case("profile-csv", tool, args, op, files=files,
                          stdin=mutated if use_stdin else None,
                          targets={"out.csv": sentinel("out.csv")}, expect=expect, fault=fault,
                          baseline=key, main_output="out.csv"))
    return cases


def profile_baselines():
    files = {"rt.csv": CTX.rt_csv, "prof.csv": CTX.profile_csv}
    return [
        ("prof-pathcheck", baseline_case("pathcheck", ["rt.csv", "--profile-in", "prof.csv",
                                                       "-o", "out.csv"], "original", files)),
        ("prof-pathsim", baseline_case("pathsim", ["rt.csv", "--profile-in", "prof.csv",
                                                   "--duration", "2", "-o", "out.csv"],
                                       "original", files)),
    ]


# ---- flags ---------------------------------------------------------------------------------

OPT_RE = re.compile(r"^\s+(?:-\w,)?(--[\w-]+)(?:,--[\w-]+)?\s+(TEXT|FLOAT|UINT|INT)(\S*)(.*)$")


def parse_help(tool):
    """Options of a tool from its --help: name -> (type, constraint text, description)."""
    res = run_process([os.path.join(CTX.bin, tool), "--help"], CTX.work, timeout=10)
    opts = {}
    lines = res.stdout.decode().split("\n")
    for k, line in enumerate(lines):
        m = OPT_RE.match(line)
        if not m:
            continue
        name, typ, constraint, rest = m.groups()
        desc = rest.strip()
        j = k + 1
        while j < len(lines) and lines[j].startswith(" " * 20) and not OPT_RE.match(lines[j]):
            desc += " " + lines[j].strip()
            j += 1
        # a wrapped constraint such as 'FLOAT:NUMBER in [0, 1000] m/s'
        full = (constraint + " " + desc).strip()
        opts[name] = (typ, full)
    return opts


RANGE_RE = re.compile(r"(NUMBER|INTEGER) in \[([-+0-9.e]+), ([-+0-9.e]+)\]")
FLOAT_LIT = re.compile(r"^[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?$")

ABSURD = ["-1", "0", "nan", "inf", "1e308", "-1e308", "", "0x10", "1e-300", "9" * 400,
          "1" * 20000, "x" * 5000, "NaN", "-inf", "-0", "1e309", "18446744073709551616",
          "4294967297", "+1", " 1", "1 ", "1e", "1..2", "\uff11", "1,5", "5e-324", "-nan",
          "0.0000001", "1000000000", "1000000001", "2147483648"]
ABSURD_QUICK = ["-1", "nan", "inf", "1e308", "", "0x10", "9" * 400]
STRUCTURED_QUICK = ["nan", "", "0x10"]


def value_verdict(typ, constraint, value):
    """'reject' if README's rules say the value must be refused, else 'any'."""
    v = value
    if v in ("", ) or v != v.strip():
        return "reject" if v.strip() == "" else "any"
    m = RANGE_RE.search(constraint)
    if typ == "FLOAT":
        if not FLOAT_LIT.match(v):
            return "reject"
        x = float(v)
        if x != x or x in (float("inf"), float("-inf")):
            return "reject"
        if m and not (float(m.group(2)) <= x <= float(m.group(3))):
            return "reject"
        return "any"
    if typ in ("UINT", "INT"):
        if not re.match(r"^\d+$", v):
            return "reject" if not re.match(r"^[-+]?\d+$", v) or v.startswith("-") or \
                typ == "UINT" else "any"
        if len(v) > 30:
            return "reject"
        x = int(v)
        if m and not (float(m.group(2)) <= x <= float(m.group(3))):
            return "reject"
        if "POSITIVE" in constraint and x <= 0:
            return "reject"
        if x >= 2 ** 64:
            return "reject"
        return "any"
    return "any"


# Templates for the numeric TEXT flags (README: "--wind N,E,D" ...): each component is replaced.
STRUCTURED = {
    "--wind": ["1", ",", "2", ",", "0"],
    "--gust": ["0.5", ":", "1", ":", "0", ",", "3", ",", "0"],
    "--turbulence": ["1", ":", "50"],
    "--speed-steps": ["0", ":", "3", ",", "1", ":", "5"],
}


def flag_base(tool, flag):
    """(args without the flag, files, targets, fault) for a quick run of tool."""
    circle = read_file(os.path.join(REPO, "paths", "circle.yaml"))
    files = {"rt.csv": CTX.rt_csv, "in.yaml": circle}
    out = "out.mcap" if flag == "--chunk-size" else "out.csv"
    if tool == "pathc":
        args = ["in.yaml", "--step", "0.1", "-o", out]
        if flag == "--step":
            args = ["in.yaml", "-o", out]
        if flag == "--margin":
            args += ["--speed", "5"]
    elif tool == "pathcheck":
        args = ["rt.csv", "--speed", "5", "-o", out]
        if flag == "--speed":
            args = ["rt.csv", "-o", out]
        # (Each flag with the mode it belongs to: pathcheck refuses the flags a run ignores.)
        if flag in ("--accel-max", "--jerk-max", "--start-speed", "--end-speed", "--speed-max"):
            args += ["--profile-out", "prof.csv"]
        if flag == "--speed-max":
            args += ["--vmax"]
        if flag == "--rate":
            args += ["--trajectory", "traj.csv"]
        if flag in ("--waypoint-spacing", "--chord-tolerance", "--speed-step"):
            args += ["--trajectory", "lap.plan", "--origin", "47.3977,8.5456,488"]
        if flag == "--step":
            args[0] = "in.yaml"
    else:
        args = ["rt.csv", "--duration", "2", "-o", out]
        if flag == "--duration":
            args = ["rt.csv", "-o", out]
        if flag == "--seed":
            args += ["--turbulence", "1"]
        if flag == "--jobs":
            args += ["--sweep", "speed=4"]
    targets = {out: sentinel(out)}
    new = [f for f in ("prof.csv", "traj.csv", "lap.plan") if f in args]
    return args, files, targets, new


def flag_cases(rng, quick):
    cases = []
    values = ABSURD_QUICK if quick else ABSURD
    for tool in TOOLS:
        opts = parse_help(tool)
        CTX.help_options[tool] = opts
        for flag in sorted(opts):
            typ, constraint = opts[flag]
            numeric = typ in ("FLOAT", "UINT", "INT")
            if numeric:
                for v in values:
                    args, files, targets, new = flag_base(tool, flag)
                    verdict = value_verdict(typ, constraint, v)
                    cases.append(Case("flags", tool, args + [flag, v], "%s %r" % (
                        flag, v if len(v) < 30 else v[:10] + "...(%d)" % len(v)), files=files,
                        targets=targets, new_outputs=new, expect=verdict))
            elif flag in STRUCTURED:
                template = STRUCTURED[flag]
                slots = [k for k, t in enumerate(template) if t not in (",", ":")]
                for slot in slots:
                    for v in (STRUCTURED_QUICK if quick else values):
                        parts = list(template)
                        parts[slot] = v
                        value = "".join(parts)
                        verdict = "reject" if v.strip() == "" or not FLOAT_LIT.match(v.strip()) \
                            or float(v) != float(v) or abs(float(v)) == float("inf") else "any"
                        if flag == "--wind" and verdict == "any" and abs(float(v)) > 150:
                            verdict = "reject"
                        args, files, targets, new = flag_base(tool, flag)
                        cases.append(Case("flags", tool, args + [flag, value],
                                          "%s component %d = %r" % (
                                              flag, slot, v if len(v) < 30 else v[:10] + "..."),
                                          files=files, targets=targets, new_outputs=new,
                                          expect=verdict))
                for value in ([] if quick else [
                        "", ",", "1,2", "1,2,3,4", "::", "1:2:3:4:5", "1;2;3", "a,b,c", "1,,2",
                        " ", "0:0:0,0,0", "-1:1:0,0,0", "1e308,0,0"]):
                    args, files, targets, new = flag_base(tool, flag)
                    cases.append(Case("flags", tool, args + [flag, value], "%s %r" % (
                        flag, value), files=files, targets=targets, new_outputs=new,
                        expect="reject" if value.strip() in ("", ",", "::", "1;2;3", "a,b,c",
                                                              "1,,2") else "any"))
            elif "{" in constraint:
                for v in ["", "bogus", "CSV", "x" * 5000, "csv,mcap"]:
                    args, files, targets, new = flag_base(tool, flag)
                    cases.append(Case("flags", tool, args + [flag, v], "%s %r" % (flag, v[:20]),
                                      files=files, targets=targets, new_outputs=new,
                                      expect="reject"))
        # the same input twice on stdin, unknown and repeated flags, a missing value
        args, files, targets, new = flag_base(tool, "")
        specials = [
            (args + ["--bogus-flag"], "unknown flag"),
            (args + [args[-2]], "a flag without its value"),
            ([a if a not in ("in.yaml", "rt.csv") else "" for a in args], "empty input name"),
            (args + ["extra_positional"], "a second positional"),
        ]
        if tool != "pathc":
            specials.append((["-", "--vehicle", "-", "-o", "out.csv"], "two inputs on stdin"))
            specials.append((["-", "--profile-in", "-", "-o", "out.csv"], "two inputs on stdin"))
        specials.append((args + ["-o", "out2.csv"], "-o given twice"))
        for a, op in specials:
            cases.append(Case("flags", tool, a, op, files=files, targets=targets,
                              new_outputs=["out2.csv"], expect="reject", stdin=b""))
        # file-valued flags
        for flag in ("--vehicle", "--profile-in"):
            if flag not in opts:
                continue
            for v in ["", "missing.yaml", ".", "/dev/null", "/dev/zero", "dir/"]:
                args, files, targets, new = flag_base(tool, flag)
                if flag == "--profile-in":
                    args = [a for a in args if a != "--speed" and a != "5"]
                if tool == "pathc" and flag == "--vehicle":
                    args += ["--speed", "5"]
                files = dict(files)
                files["dir/x"] = b""
                cases.append(Case("flags", tool, args + [flag, v], "%s %r" % (flag, v),
                                  files=files, targets=targets, new_outputs=new,
                                  expect="reject", fault=v if v == "/dev/null" else None))
        # output-valued flags
        for flag in ("-o", "--fitted", "--profile-out", "--output-off", "--plot"):
            if flag != "-o" and flag not in opts:
                continue
            values_out = ["", ".", "missing/sub/out.csv", "x" * 300 + ".csv",
                          "file.txt/out.csv", "in.yaml" if tool == "pathc" else "rt.csv"]
            if flag == "--plot":  # a folder, created if missing: '.' and missing/ are fine
                values_out = ["", "x" * 300, "file.txt/plots", "in.yaml"]
            for v in values_out:
                args, files, targets, new = flag_base(tool, flag)
                files = dict(files)
                files["file.txt"] = b"a file\n"
                extra = []
                if flag == "--fitted":
                    extra = ["--speed", "5"]
                if flag == "--output-off":
                    extra = ["--compare"]
                if flag == "-o":
                    i = args.index("-o")
                    args = args[:i] + args[i + 2:]
                    targets = {}
                cases.append(Case("flags", tool, args + extra + [flag, v], "%s %r" % (
                    flag, v[:30]), files=files, targets=targets, new_outputs=new,
                    expect="reject"))
    return cases


# ---- special inputs --------------------------------------------------------------------------

def input_cases(rng, quick):
    cases = []
    binary = bytes(rng.randrange(256) for _ in range(4096))
    specials = [
        ("missing file", None, "missing.yaml", None),
        ("a folder", None, ".", None),
        ("/dev/null", None, "/dev/null", "/dev/null"),
        ("/dev/zero (endless)", None, "/dev/zero", None),
        ("random binary", binary, "in.bin", None),
        ("MCAP file", CTX.mcap, "in.mcap", None),
        ("MCAP file named .csv", CTX.mcap, "in.csv", None),
        ("empty stdin", None, "-", "<stdin>"),
        ("65 MiB text", None, "big.yaml", None),
        ("one 2 MiB line", b"commands: " + b"x" * (2 << 20), "in.yaml", "in.yaml"),
        ("UTF-16 script", read_file(os.path.join(REPO, "paths", "circle.yaml")).decode()
         .encode("utf-16"), "in.yaml", "in.yaml"),
        ("CSV header, YAML name", CTX.rt_csv, "in.yaml", None),
        ("YAML, CSV name", read_file(os.path.join(REPO, "paths", "circle.yaml")), "in.csv",
         "in.csv"),
    ]
    for tool in TOOLS:
        for op, data, name, fault in specials:
            if quick and (name == "big.yaml" or (name == "/dev/zero" and tool != "pathc")):
                continue  # slow (seconds to a minute): full runs only
            files = {}
            if data is not None:
                files[name] = data
            args = [name, "-o", "out.csv"]
            if tool == "pathsim":
                args += ["--duration", "2"]
            if tool == "pathcheck":
                args += ["--speed", "5"]
            if name == "big.yaml":
                files = {}
                args[0] = CTX.big_text
            expect = "reject"
            if op in ("YAML, CSV name", "UTF-16 script"):
                expect = "any"  # a YAML parser may read UTF-16 with a BOM
            if op == "CSV header, YAML name" and tool != "pathc":
                expect = "any"  # README: a path CSV is detected by its header
            cases.append(Case("inputs", tool, args, op, files=files,
                              stdin=b"" if name == "-" else None,
                              targets={"out.csv": sentinel("out.csv")}, expect=expect,
                              fault=fault))
        # the vehicle and the profile as special files
        for op, data, name in [("vehicle: a path CSV", CTX.rt_csv, "v.yaml"),
                               ("vehicle: random binary", binary, "v.yaml"),
                               ("vehicle: MCAP", CTX.mcap, "v.yaml")]:
            args = ["rt.csv" if tool != "pathc" else "in.yaml", "--vehicle", name, "-o",
                    "out.csv", "--speed", "5"]
            if tool == "pathsim":
                args += ["--duration", "2"]
            cases.append(Case("inputs", tool, args, op,
                              files={name: data, "rt.csv": CTX.rt_csv,
                                     "in.yaml": read_file(os.path.join(REPO, "paths",
                                                                       "circle.yaml"))},
                              targets={"out.csv": sentinel("out.csv")}, expect="reject"))
        # an output that is also an input, by name, symlink and hard link
        for how in ("same name", "./ prefix", "symlink", "hardlink"):
            inp = "rt.csv" if tool != "pathc" else "in.yaml"
            cases.append(alias_case(tool, inp, how))
    return cases


def alias_case(tool, inp, how):
    data = CTX.rt_csv if inp == "rt.csv" else read_file(os.path.join(REPO, "paths",
                                                                     "circle.yaml"))
    out = {"same name": inp, "./ prefix": "./" + inp, "symlink": "alias", "hardlink": "alias"}[how]
    args = [inp, "-o", out]
    if tool == "pathsim":
        args += ["--duration", "2"]
    case = Case("inputs", tool, args, "output is the input (%s)" % how, files={inp: data},
                targets={}, expect="reject")
    case.alias = how
    case.alias_target = inp
    return case


# ---- interactive sessions -------------------------------------------------------------------

SESSION_LINES = [
    "straight 40", "turn 90", "turn -90 radius 15 ramp 3", "climb by 10", "climb to 0",
    "helix 720 radius 20", "turn 90 axis 0 0 1 kmax 0.2", "undo", "list", "set radius 15",
    "set kmax 0.1", "set omega_n 2", "set ramp 1", "set step 0.05", "set speed 8", "fit",
    "fit last", "help", "turn: {angle_deg: 90}", "straight: {length_m: 10}",
    "straight nan", "straight inf", "straight -5", "straight 1e308", "straight 0",
    "straight 1e9", "turn 0", "turn nan", "turn 90 radius 0", "turn 90 radius -1",
    "turn 90 radius 1e-300", "turn 90 axis 1 0 0", "turn 90 axis 0 0 0", "turn 90 axis nan 0 1",
    "turn 90 ramp 1e6", "helix 360 radius 0", "helix 0 radius 10", "climb by 1e308",
    "climb to 95", "climb by nan", "set step 0", "set step 1e-300", "set step nan",
    "set step -1", "set speed 0", "set speed inf", "set speed 1e308", "set kmax 0",
    "set omega_n 0", "set omega_n 1e308", "set ramp -1", "save missing/sub/x.yaml", "save ",
    "save .", "save saved.yaml", "plot missing\x00dir", "bogus", "", "   ", "turn", "turn 90 radius",
    "\xff\xfe", "x" * 100000, "{", "turn: {angle_deg: .nan}", "- straight: {length_m: 5}",
    "undo", "undo", "undo", "list", "quit",
]


def interactive_cases(rng, n):
    cases = []
    for k in range(n):
        lines = [rng.choice(SESSION_LINES) for _ in range(rng.randint(1, 25))]
        if rng.random() < 0.3:
            lines.append("save s.yaml")
        data = ("\n".join(lines) + ("\n" if rng.random() < 0.8 else "")).encode("utf-8",
                                                                                "surrogateescape")
        args = ["-i", "-o", "out.csv"]
        if rng.random() < 0.4:
            args += ["--speed", "6"]
        cases.append(Case("interactive", "pathc", args, "session: " + " / ".join(
            l[:20] for l in lines)[:300], stdin=data, targets={"out.csv": sentinel("out.csv")},
            outputs_on_error_ok=True, multi_line_ok=True))
    return cases


# --------------------------------------------------------------------------------------------
# Scenario tests (sequential): signals, full disk, read-only folders, concurrent writers
# --------------------------------------------------------------------------------------------

class Scenario:
    """Collects runs and defects of the sequential tests."""

    def __init__(self, category):
        self.category = category
        self.runs = 0
        self.rc = collections.Counter()
        self.defects = []
        self.notes = []

    def record(self, rc, timed_out=False):
        self.runs += 1
        if timed_out:
            self.rc["timeout"] += 1
        elif rc is not None and rc < 0:
            self.rc["sig"] += 1
        else:
            self.rc[rc if rc in (0, 1, 2, 3) else "other"] += 1

    def defect(self, tool, kind, detail, cmd):
        case = Case(self.category, tool, [], cmd)
        case.cid = -1
        d = Defect(case, kind, detail)
        d.cmd = cmd
        self.defects.append(d)


def fresh_dir(name):
    d = os.path.join(CTX.scen_dir, name)
    if os.path.lexists(d):
        shutil.rmtree(d, ignore_errors=True)
    os.makedirs(d)
    return d


def reference_output(tool, args, name, files=None):
    """Runs a command once without interference and returns the bytes of output name."""
    d = fresh_dir("ref-%s" % hashlib.sha1(repr((tool, args)).encode()).hexdigest()[:10])
    for n, data in (files or {}).items():
        with open(os.path.join(d, n), "wb") as f:
            f.write(data)
    res = run_process([os.path.join(CTX.bin, tool)] + args, d, timeout=120)
    data = read_file(os.path.join(d, name))
    shutil.rmtree(d, ignore_errors=True)
    if res.rc != 0 or data is None:
        raise RuntimeError("reference run failed: %s %s: %s" % (tool, args, res.stderr[:500]))
    return data


def check_scenario_result(sc, tool, cmd, res, folder, expect_rc, targets, allow_new=(),
                          one_line=True, references=None, record=True):
    """Common checks; targets: name -> previous bytes (None: did not exist).
    references: name -> list of acceptable complete contents. With record=False only the
    folder's outputs are checked (a second folder of the same run)."""
    if not record:
        check_outputs(sc, tool, cmd, res, folder, targets, allow_new, references)
        return
    sc.record(res.rc, res.timed_out)
    if res.timed_out:
        sc.defect(tool, "hang", "no exit after %.0f s" % res.elapsed, cmd)
        return
    why = crash_reason(res)
    if why:
        sc.defect(tool, "crash", why + ": " + first_line(res), cmd)
    lines = stderr_lines(res)
    if expect_rc is not None and res.rc != expect_rc:
        sc.defect(tool, "unexpected exit code", "exit %s, expected %s: %s" % (
            res.rc, expect_rc, first_line(res)), cmd)
    if res.rc == 2 and one_line and len(lines) != 1:
        sc.defect(tool, "rejection not one line", describe_lines(lines), cmd)
    n = nan_in_message(res.stderr.decode("utf-8", "replace"))
    if n:
        sc.defect(tool, "nan/inf printed", "stderr: " + n, cmd)
    check_outputs(sc, tool, cmd, res, folder, targets, allow_new, references)


def check_outputs(sc, tool, cmd, res, folder, targets, allow_new, references):
    for name, previous in targets.items():
        now = read_file(os.path.join(folder, name))
        ok = [previous] + list((references or {}).get(name, []))
        if res.rc not in (0, 1):
            if now != previous and not (previous is None and name in allow_new):
                kind = "clobbered output" if previous is not None else "half-written output"
                sc.defect(tool, kind, "%s %s although the run failed (exit %s)" % (
                    name, "changed" if previous is not None else "created", res.rc), cmd)
        elif references and name in references and now not in ok:
            why2 = complete_output(name, now) or "content is neither the previous file nor " \
                "a complete output of the run"
            sc.defect(tool, "half-written output", "%s: %s" % (name, why2), cmd)
    left = temp_leftovers(folder)
    if left:
        sc.defect(tool, "temp file left", ", ".join(left[:3]), cmd)


def scenario_signals(rng, quick):
    sc = Scenario("signals")
    race = os.path.join(REPO, "paths", "race_track.yaml")
    jobs = [
        ("pathc", [race, "--step", "0.0005", "-q", "-o", "target.csv"], ["target.csv"], 1.3),
        ("pathc", [race, "--step", "0.001", "-q", "-o", "target.mcap"], ["target.mcap"], 1.0),
        ("pathsim", [race, "--laps", "50", "-q", "-o", "log.csv"], ["log.csv"], 1.6),
        ("pathsim", [race, "--laps", "15", "--compare", "-q", "-o", "a.csv", "--output-off",
                     "b.csv"], ["a.csv", "b.csv"], 1.0),
        ("pathcheck", [race, "--step", "0.0005", "--speed", "5", "-o", "req.csv",
                       "--profile-out", "prof.csv"], ["req.csv", "prof.csv"], 1.5),
    ]
    refs = {}
    for tool, args, outs, _ in jobs:
        for o in outs:
            refs[(tool, o)] = reference_output(tool, args, o)
    trials = 1 if quick else 12
    sigs = [signal.SIGINT, signal.SIGTERM, signal.SIGHUP]
    for tool, args, outs, span in jobs:
        for t in range(trials):
            sig = sigs[t % 3]
            delay = rng.uniform(0.02, span)
            folder = fresh_dir("sig")
            targets = {}
            for o in outs:
                if rng.random() < 0.8:  # mostly an existing target, sometimes a new file
                    targets[o] = sentinel(o)
                    with open(os.path.join(folder, o), "wb") as f:
                        f.write(targets[o])
                else:
                    targets[o] = None
            cmd = "cd %s && %s %s & sleep %.2f; kill -%s $!" % (
                "DIR", tool, " ".join(shlex.quote(a) for a in args), delay, sig.name[3:])
            res = signal_run(tool, args, folder, sig, delay)
            refset = {o: [refs[(tool, o)]] for o in outs}
            # death by the signal sent, or exit 0 if it finished first
            acceptable = (0, -sig, 128 + sig)
            sc.record(res.rc, res.timed_out)
            if res.timed_out:
                sc.defect(tool, "hang", "no exit %.0f s after %s" % (CTX.timeout, sig.name), cmd)
                continue
            if res.rc not in acceptable:
                why = crash_reason(res) or "exit %s" % res.rc
                sc.defect(tool, "crash" if res.rc not in (1, 2) else "unexpected exit code",
                          "after %s at %.2f s: %s: %s" % (sig.name, delay, why,
                                                          first_line(res)), cmd)
            states = []
            for o in outs:
                now = read_file(os.path.join(folder, o))
                if now == targets[o]:
                    states.append("old")
                elif now == refs[(tool, o)]:
                    states.append("new")
                else:
                    states.append("bad")
                    sc.defect(tool, "half-written output", "%s after %s at %.2f s: %s" % (
                        o, sig.name, delay, complete_output(o, now) or
                        "neither the previous content nor the complete output"), cmd)
            if res.rc == 0 and "old" in states:
                sc.defect(tool, "clobbered output", "exit 0 but an output was not written",
                          cmd)
            if len(outs) > 1 and "old" in states and "new" in states:
                sc.defect(tool, "clobbered output", "outputs committed partly (%s) after %s at "
                          "%.2f s" % (", ".join("%s %s" % x for x in zip(outs, states)),
                                      sig.name, delay), cmd)
            left = temp_leftovers(folder)
            if left:
                sc.defect(tool, "temp file left", "after %s at %.2f s: %s" % (
                    sig.name, delay, ", ".join(left)), cmd)
    # a signal that was ignored when the tool started (nohup, background jobs) must stay
    # ignored: the run goes on and writes its output
    for tool, args, outs, span in jobs[:1] if quick else jobs[:3]:
        for sig in (signal.SIGHUP, signal.SIGINT):
            folder = fresh_dir("sig-ign")
            delay = rng.uniform(0.1, span * 0.6)
            cmd = "cd DIR && (trap '' %s; %s %s & sleep %.2f; kill -%s $!; wait)" % (
                sig.name[3:], tool, " ".join(shlex.quote(a) for a in args), delay, sig.name[3:])
            res = signal_run(tool, args, folder, sig, delay, ignore=sig)
            sc.record(res.rc, res.timed_out)
            got = [read_file(os.path.join(folder, o)) for o in outs]
            if res.rc != 0 or any(g != refs[(tool, o)] for g, o in zip(got, outs)):
                sc.defect(tool, "ignored signal breaks the run", "%s ignored (nohup) and sent at "
                          "%.2f s: exit %s, output %s: %s" % (
                              sig.name, delay, res.rc,
                              "complete" if all(g == refs[(tool, o)] for g, o in zip(got, outs))
                              else "missing or incomplete", first_line(res)), cmd)
            left = temp_leftovers(folder)
            if left:
                sc.defect(tool, "temp file left", "ignored %s: %s" % (sig.name, ", ".join(left)),
                          cmd)
    return sc


def signal_run(tool, args, folder, sig, delay, ignore=None):
    def pre():
        reset_signals()
        if ignore is not None:
            signal.signal(ignore, signal.SIG_IGN)
    res = Result()
    with open(os.devnull, "wb") as out:
        err = tempfile.TemporaryFile()
        proc = subprocess.Popen([os.path.join(CTX.bin, tool)] + args, cwd=folder,
                                stdin=subprocess.DEVNULL, stdout=out, stderr=err,
                                start_new_session=True, preexec_fn=pre, env=CTX.env)
        time.sleep(delay)
        try:
            proc.send_signal(sig)
        except ProcessLookupError:
            pass
        try:
            res.rc = proc.wait(timeout=CTX.timeout + 60)
        except subprocess.TimeoutExpired:
            res.timed_out = True
            os.killpg(proc.pid, signal.SIGKILL)
            res.rc = proc.wait()
        err.seek(0)
        res.stderr = err.read(1 << 20)
        err.close()
    return res


def mount(*args):
    r = subprocess.run(["mount"] + list(args), capture_output=True)
    return r.returncode == 0, r.stderr.decode().strip()


def umount(d):
    subprocess.run(["umount", d], capture_output=True)


def scenario_full_disk(rng, quick):
    sc = Scenario("full-disk")
    mnt = fresh_dir("full")
    ok, why = mount("-t", "tmpfs", "-o", "size=1m", "tmpfs", mnt)
    if not ok:
        sc.notes.append("skipped: cannot mount a tmpfs (%s)" % why)
        return sc
    CTX.mounts.append(mnt)
    normal = fresh_dir("full-normal")
    race = os.path.join(REPO, "paths", "race_track.yaml")
    circle = os.path.join(REPO, "paths", "circle.yaml")
    F = lambda n: os.path.join(mnt, n)
    N = lambda n: os.path.join(normal, n)
    tests = [
        # (tool, args, targets: path -> existing?, expect rc, fill bytes to leave free)
        ("pathc", [race, "-q", "-o", F("out.csv")], {F("out.csv"): True}, 2, None),
        ("pathc", [race, "-q", "-o", F("new.csv")], {F("new.csv"): False}, 2, None),
        ("pathc", [race, "-q", "-o", F("out.mcap"), "--compression", "none"],
         {F("out.mcap"): True}, 2, None),
        ("pathc", [circle, "--step", "0.5", "-q", "-o", F("small.csv")],
         {F("small.csv"): True}, None, 3000),
        ("pathc", [circle, "--step", "0.2", "-q", "-o", F("small.csv")],
         {F("small.csv"): True}, 2, 2000),
        ("pathc", [race, "--speed", "7", "-q", "--fitted", N("fit.yaml"),
                   "-o", F("out.csv")], {N("fit.yaml"): True, F("out.csv"): True}, 2, None),
        ("pathc", [race, "--speed", "7", "-q", "--fitted", F("fit.yaml"), "-o", N("out.csv")],
         {N("out.csv"): True, F("fit.yaml"): True}, 2, 100),
        ("pathsim", [race, "-q", "-o", F("log.csv")], {F("log.csv"): True}, 2, None),
        ("pathsim", [race, "-q", "--compare", "-o", N("a.csv"), "--output-off", F("b.csv")],
         {N("a.csv"): True, F("b.csv"): True}, 2, None),
        ("pathsim", [race, "-q", "--compare", "-o", F("a.csv"), "--output-off", N("b.csv")],
         {F("a.csv"): True, N("b.csv"): True}, 2, None),
        ("pathcheck", [race, "--speed", "5", "-o", F("req.csv"), "--profile-out",
                       N("prof.csv")], {F("req.csv"): True, N("prof.csv"): True}, 2, None),
        ("pathcheck", [race, "--speed", "5", "-o", N("req.csv"), "--profile-out",
                       F("prof.csv")], {N("req.csv"): True, F("prof.csv"): True}, 2, 500),
    ]
    try:
        for tool, args, outs, expect, fill in tests:
            for d in (mnt, normal):
                for n in os.listdir(d):
                    os.unlink(os.path.join(d, n))
            targets = {}
            for p, existing in outs.items():
                if existing:
                    with open(p, "wb") as f:
                        f.write(sentinel(os.path.basename(p)))
            if fill is not None:
                fill_to(mnt, fill)
            for p, existing in outs.items():
                targets[os.path.basename(p)] = read_file(p) if existing else None
            cmd = "%s %s   (%s: 1 MiB tmpfs%s)" % (tool, " ".join(args), mnt,
                                                   ", filled to %d bytes free" % fill if fill
                                                   else "")
            res = run_process([os.path.join(CTX.bin, tool)] + args, normal, timeout=CTX.timeout)
            # check each folder separately (targets are by base name)
            for k, folder in enumerate((mnt, normal)):
                t = {os.path.basename(p): targets[os.path.basename(p)] for p in outs
                     if os.path.dirname(p) == folder}
                check_scenario_result(sc, tool, cmd, res, folder, None, t, record=k == 0)
            if expect is not None and res.rc != expect:
                sc.defect(tool, "unexpected exit code", "exit %s, expected %s: %s" % (
                    res.rc, expect, first_line(res)), cmd)
            if res.rc == 0:
                for p in outs:
                    bad = complete_output(p, read_file(p))
                    if bad:
                        sc.defect(tool, "half-written output", "%s %s (exit 0)" % (p, bad), cmd)
        # stdout on the full disk, stderr on the full disk and on /dev/full
        fill_to(mnt, 0)
        for tool, args in [("pathc", [race, "-q"]), ("pathsim", [race, "-q", "-o", "-"]),
                           ("pathcheck", [race, "--speed", "5", "-o", "-"])]:
            res = run_process([os.path.join(CTX.bin, tool)] + args, normal, timeout=CTX.timeout,
                              stdout_path=F("stdout.txt"))
            cmd = "%s %s > %s (full tmpfs)" % (tool, " ".join(args), F("stdout.txt"))
            check_scenario_result(sc, tool, cmd, res, mnt, 2, {})
        for tool, args in [("pathc", [race, "-o", N("ok.csv")]),
                           ("pathcheck", [race, "--speed", "5", "-o", N("ok.csv")]),
                           ("pathsim", [circle, "-o", N("ok.csv")])]:
            for errp in (F("stderr.txt"), "/dev/full"):
                if os.path.exists(N("ok.csv")):
                    os.unlink(N("ok.csv"))
                res = run_process([os.path.join(CTX.bin, tool)] + args, normal,
                                  timeout=CTX.timeout, stderr_path=errp)
                cmd = "%s %s 2> %s" % (tool, " ".join(args), errp)
                sc.record(res.rc, res.timed_out)
                why = crash_reason(res)
                if res.timed_out or why or res.rc != 0:
                    sc.defect(tool, "crash" if why else "unexpected exit code",
                              "stderr unwritable: exit %s (%s)" % (res.rc, why or "expected 0"),
                              cmd)
                bad = complete_output("ok.csv", read_file(N("ok.csv")))
                if bad:
                    sc.defect(tool, "half-written output", "stderr unwritable: ok.csv " + bad,
                              cmd)
        # -o /dev/full: a device is written into; the failure must be a clean exit 2
        for tool, args in [("pathc", [race, "-q", "-o", "/dev/full"]),
                           ("pathcheck", [race, "--speed", "5", "-o", "/dev/full"]),
                           ("pathsim", [circle, "-q", "-o", "/dev/full"]),
                           ("pathc", [race, "-q", "-o", "/dev/full", "--format", "mcap"])]:
            res = run_process([os.path.join(CTX.bin, tool)] + args, normal, timeout=CTX.timeout)
            check_scenario_result(sc, tool, "%s %s" % (tool, " ".join(args)), res, normal, 2, {})
    finally:
        umount(mnt)
        CTX.mounts.remove(mnt)
    return sc


def fill_to(mnt, free):
    """Fills the tmpfs at mnt so that about `free` bytes stay free."""
    st = os.statvfs(mnt)
    avail = st.f_bavail * st.f_frsize
    size = max(0, avail - free)
    with open(os.path.join(mnt, "filler"), "wb") as f:
        try:
            f.write(b"\0" * size)
        except OSError:
            pass


def scenario_folders(rng, quick):
    sc = Scenario("folders")
    race = os.path.join(REPO, "paths", "race_track.yaml")
    circle = os.path.join(REPO, "paths", "circle.yaml")
    # a read-only folder: as root permissions do not stop us, so a tmpfs remounted read-only
    ro = fresh_dir("ro")
    normal = fresh_dir("ro-normal")
    ok, why = mount("-t", "tmpfs", "-o", "size=4m", "tmpfs", ro)
    ro_cases = [
        ("pathc", [circle, "-q", "-o", os.path.join(ro, "out.csv")], {"out.csv": True}),
        ("pathc", [circle, "-q", "-o", os.path.join(ro, "new.csv")], {"new.csv": False}),
        ("pathcheck", [circle, "--speed", "5", "-o", os.path.join(normal, "req.csv"),
                       "--profile-out", os.path.join(ro, "prof.csv")], {"prof.csv": True}),
        ("pathsim", [circle, "-q", "--compare", "-o", os.path.join(normal, "a.csv"),
                     "--output-off", os.path.join(ro, "b.csv")], {"b.csv": True}),
        ("pathc", [circle, "--speed", "5", "-q", "--fitted", os.path.join(ro, "fit.yaml"),
                   "-o", os.path.join(normal, "out.csv")], {"fit.yaml": True}),
    ]
    if ok:
        CTX.mounts.append(ro)
        try:
            for n in ("out.csv", "prof.csv", "b.csv", "fit.yaml"):
                with open(os.path.join(ro, n), "wb") as f:
                    f.write(sentinel(n))
            ok2, why2 = mount("-o", "remount,ro", ro)
            if not ok2:
                sc.notes.append("read-only tmpfs skipped: remount failed (%s)" % why2)
            else:
                for tool, args, outs in ro_cases:
                    for n in os.listdir(normal):
                        os.unlink(os.path.join(normal, n))
                    for n in ("req.csv", "a.csv", "out.csv"):
                        with open(os.path.join(normal, n), "wb") as f:
                            f.write(sentinel(n))
                    res = run_process([os.path.join(CTX.bin, tool)] + args, normal,
                                      timeout=CTX.timeout)
                    cmd = "%s %s   (%s: read-only tmpfs)" % (tool, " ".join(args), ro)
                    t = {n: (sentinel(n) if e else None) for n, e in outs.items()}
                    check_scenario_result(sc, tool, cmd, res, ro, 2, t)
                    t2 = {n: sentinel(n) for n in ("req.csv", "a.csv", "out.csv")}
                    check_scenario_result(sc, tool, cmd, res, normal, 2, t2, record=False)
        finally:
            umount(ro)
            CTX.mounts.remove(ro)
    else:
        sc.notes.append("read-only tmpfs skipped: %s" % why)
    # chmod 555 as an unprivileged user (root bypasses permissions), if 'nobody' exists
    try:
        import pwd
        nobody = pwd.getpwnam("nobody")
    except (KeyError, ImportError):
        nobody = None
    if nobody is not None and os.access(os.path.join(CTX.bin, "pathc"), os.X_OK):
        d = fresh_dir("chmod555")
        os.chmod(d, 0o755)
        with open(os.path.join(d, "out.csv"), "wb") as f:
            f.write(sentinel("out.csv"))
        os.chmod(os.path.join(d, "out.csv"), 0o666)
        os.chmod(d, 0o555)

        def as_nobody():
            reset_signals()
            os.setgid(nobody.pw_gid)
            os.setuid(nobody.pw_uid)
        for tool, args in [("pathc", [circle, "-q", "-o", "out.csv"]),
                           ("pathc", [circle, "-q", "-o", "new.csv"]),
                           ("pathsim", [circle, "-q", "-o", "out.csv"])]:
            res = run_process([os.path.join(CTX.bin, tool)] + args, d, timeout=CTX.timeout,
                              preexec=as_nobody)
            cmd = "%s %s   (as nobody in a chmod 555 folder)" % (tool, " ".join(args))
            if res.rc == 126 or b"Permission denied" in res.stderr and b"exec" in res.stderr:
                sc.notes.append("chmod 555 as nobody skipped: cannot execute the tools")
                break
            check_scenario_result(sc, tool, cmd, res, d, 2, {"out.csv": sentinel("out.csv"),
                                                             "new.csv": None})
        os.chmod(d, 0o755)
    # several outputs commit together (README): one that cannot be renamed into place (a name
    # too long for the file system: the temporary name is shortened, so only rename fails), or
    # a --plot folder that cannot be made, must leave the other, existing output unchanged
    d = fresh_dir("atomic")
    long_name = "x" * 300
    combos = [
        ("pathc", [circle, "--step", "0.1", "--speed", "5", "-q"], "-o", ".csv", "--fitted",
         ".yaml"),
        ("pathcheck", ["rt.csv", "--speed", "5"], "-o", ".csv", "--profile-out", ".csv"),
        ("pathsim", ["rt.csv", "--duration", "2", "-q", "--compare"], "-o", ".csv",
         "--output-off", ".csv"),
    ]
    with open(os.path.join(d, "rt.csv"), "wb") as f:
        f.write(CTX.rt_csv)
    for tool, base, fa, ea, fb, eb in combos:
        for failing in (fa, fb):
            ok_flag, ok_ext = (fb, eb) if failing == fa else (fa, ea)
            bad_ext = ea if failing == fa else eb
            kept = "kept" + ok_ext
            with open(os.path.join(d, kept), "wb") as f:
                f.write(sentinel(kept))
            args = base + [ok_flag, kept, failing, long_name + bad_ext]
            res = run_process([os.path.join(CTX.bin, tool)] + args, d, timeout=CTX.timeout)
            cmd = "%s %s   (%s: a %d-character name)" % (tool, " ".join(
                a if len(a) < 60 else "x...%s" % bad_ext for a in args), failing, 300 +
                len(bad_ext))
            check_scenario_result(sc, tool, cmd, res, d, 2, {kept: sentinel(kept)})
    for plot in ("rt.csv/plots", "x" * 300):
        with open(os.path.join(d, "kept.csv"), "wb") as f:
            f.write(sentinel("kept.csv"))
        args = [circle, "--step", "0.1", "-q", "-o", "kept.csv", "--plot", plot]
        res = run_process([os.path.join(CTX.bin, "pathc")] + args, d, timeout=CTX.timeout)
        cmd = "pathc %s" % " ".join(a if len(a) < 60 else "x...(300)" for a in args)
        check_scenario_result(sc, "pathc", cmd, res, d, 2, {"kept.csv": sentinel("kept.csv")})
    # missing folders, a folder as the output, a file as a folder, symlinks, modes
    d = fresh_dir("paths")
    os.makedirs(os.path.join(d, "adir"))
    with open(os.path.join(d, "afile"), "wb") as f:
        f.write(b"a file\n")
    for tool, extra in [("pathc", []), ("pathcheck", ["--speed", "5"]), ("pathsim", [])]:
        for out in ["missing/out.csv", "missing/deeper/out.csv", "adir", "adir/", "afile/x.csv",
                    "/proc/version", "adir/" + "n" * 256 + ".csv"]:
            args = [circle] + (["-q"] if tool != "pathcheck" else []) + ["-o", out] + extra
            res = run_process([os.path.join(CTX.bin, tool)] + args, d, timeout=CTX.timeout)
            cmd = "%s %s" % (tool, " ".join(args))
            check_scenario_result(sc, tool, cmd, res, d, 2, {"afile": b"a file\n"})
            if not os.path.isdir(os.path.join(d, "adir")) or os.listdir(os.path.join(d, "adir")):
                sc.defect(tool, "clobbered output", "the folder adir was changed", cmd)
                shutil.rmtree(os.path.join(d, "adir"), ignore_errors=True)
                os.makedirs(os.path.join(d, "adir"))
            if os.path.exists(os.path.join(d, "missing")):
                sc.defect(tool, "half-written output", "created the missing folder", cmd)
                shutil.rmtree(os.path.join(d, "missing"))
    # a symlink is followed, the link stays; a replaced file keeps its mode
    with open(os.path.join(d, "real.csv"), "wb") as f:
        f.write(sentinel("real.csv"))
    os.chmod(os.path.join(d, "real.csv"), 0o640)
    os.symlink("real.csv", os.path.join(d, "link.csv"))
    os.symlink("nowhere/real.csv", os.path.join(d, "dangling.csv"))
    ref = reference_output("pathc", [circle, "-q", "-o", "x.csv"], "x.csv")
    for out in ("link.csv", "dangling.csv"):
        args = [circle, "-q", "-o", out]
        res = run_process([os.path.join(CTX.bin, "pathc")] + args, d, timeout=CTX.timeout)
        cmd = "pathc " + " ".join(args)
        if out == "link.csv":
            check_scenario_result(sc, "pathc", cmd, res, d, 0, {})
            if not os.path.islink(os.path.join(d, "link.csv")):
                sc.defect("pathc", "clobbered output", "the symbolic link was replaced", cmd)
            if read_file(os.path.join(d, "real.csv")) != ref:
                sc.defect("pathc", "half-written output", "link target not the new output", cmd)
            mode = os.stat(os.path.join(d, "real.csv")).st_mode & 0o7777
            if mode != 0o640:
                sc.defect("pathc", "mode not kept", "replaced file has mode %o, was 640" % mode,
                          cmd)
        else:
            check_scenario_result(sc, "pathc", cmd, res, d, 2, {})
    return sc


def scenario_two_writers(rng, quick):
    sc = Scenario("two-writers")
    race = os.path.join(REPO, "paths", "race_track.yaml")
    pairs = [
        (("pathc", [race, "--step", "0.002", "-q", "-o", "T.csv"]),
         ("pathc", [race, "--step", "0.0025", "-q", "-o", "T.csv"])),
        (("pathsim", [race, "--laps", "6", "-q", "-o", "T.csv"]),
         ("pathsim", [race, "--laps", "5", "--speed", "6", "-q", "-o", "T.csv"])),
        (("pathc", [race, "--step", "0.002", "-q", "-o", "T.csv"]),
         ("pathcheck", [race, "--step", "0.002", "--speed", "5", "-o", "T.csv"])),
        (("pathc", [race, "--step", "0.002", "-q", "-o", "T.mcap"]),
         ("pathsim", [race, "--laps", "3", "-q", "-o", "T.mcap"])),
    ]
    trials = 1 if quick else 8
    for a, b in pairs:
        ra = reference_output(a[0], a[1], a[1][-1])
        rb = reference_output(b[0], b[1], b[1][-1])
        target = a[1][-1]
        for t in range(trials):
            folder = fresh_dir("two")
            existing = rng.random() < 0.5
            if existing:
                with open(os.path.join(folder, target), "wb") as f:
                    f.write(sentinel(target))
            delay = rng.uniform(0, 0.3)
            procs = []
            errs = []
            for k, (tool, args) in enumerate((a, b)):
                if k == 1:
                    time.sleep(delay)
                err = tempfile.TemporaryFile()
                errs.append(err)
                procs.append(subprocess.Popen([os.path.join(CTX.bin, tool)] + args, cwd=folder,
                                              stdin=subprocess.DEVNULL,
                                              stdout=subprocess.DEVNULL, stderr=err,
                                              start_new_session=True, env=CTX.env))
            cmd = "(%s %s &); sleep %.2f; %s %s   (same target%s)" % (
                a[0], " ".join(a[1]), delay, b[0], " ".join(b[1]),
                ", existing" if existing else "")
            for (tool, _), p, err in zip((a, b), procs, errs):
                res = Result()
                try:
                    res.rc = p.wait(timeout=CTX.timeout * 3)
                except subprocess.TimeoutExpired:
                    res.timed_out = True
                    os.killpg(p.pid, signal.SIGKILL)
                    res.rc = p.wait()
                err.seek(0)
                res.stderr = err.read()
                err.close()
                sc.record(res.rc, res.timed_out)
                why = crash_reason(res)
                if res.timed_out or why or res.rc != 0:
                    sc.defect(tool, "hang" if res.timed_out else "crash" if why else
                              "unexpected exit code", "concurrent writer: exit %s %s" % (
                                  res.rc, why or first_line(res)), cmd)
            now = read_file(os.path.join(folder, target))
            if now not in (ra, rb):
                sc.defect(a[0], "half-written output", "%s is not one complete output of "
                          "either run (%s)" % (target, complete_output(target, now) or
                                               "mixed content"), cmd)
            left = temp_leftovers(folder)
            if left:
                sc.defect(a[0], "temp file left", ", ".join(left), cmd)
    return sc


# --------------------------------------------------------------------------------------------
# Main
# --------------------------------------------------------------------------------------------

def prepare(args):
    CTX.bin = os.path.abspath(args.bin)
    for t in TOOLS:
        if not os.access(os.path.join(CTX.bin, t), os.X_OK):
            sys.exit("campaign.py: %s/%s is not an executable" % (CTX.bin, t))
    CTX.timeout = args.timeout
    CTX.env = dict(os.environ, LC_ALL="C", QPATH_PROGRESS_DELAY="1000000",
                   ASAN_OPTIONS="detect_leaks=1:abort_on_error=0",
                   UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=0")
    if args.work:
        CTX.work = os.path.abspath(args.work)
        if os.path.exists(CTX.work):
            shutil.rmtree(CTX.work)
        os.makedirs(CTX.work)
    else:
        CTX.work = tempfile.mkdtemp(prefix="qpath-reliability-")
    os.chmod(CTX.work, 0o755)
    CTX.cases_dir = os.path.join(CTX.work, "cases")
    CTX.capture_dir = os.path.join(CTX.work, "capture")
    CTX.defects_dir = os.path.join(CTX.work, "defects")
    CTX.scen_dir = os.path.join(CTX.work, "scenarios")
    for d in (CTX.cases_dir, CTX.capture_dir, CTX.defects_dir, CTX.scen_dir):
        os.makedirs(d)
        os.chmod(d, 0o755)
    CTX.mounts = []
    CTX.help_options = {}
    race = os.path.join(REPO, "paths", "race_track.yaml")
    CTX.rt_csv = reference_output("pathc", [race, "--step", "0.1", "-q", "-o", "p.csv"], "p.csv")
    CTX.m3_csv = reference_output("pathc", [os.path.join(REPO, "paths", "mixed_3d.yaml"),
                                            "--step", "0.1", "-q", "-o", "p.csv"], "p.csv")
    CTX.profile_csv = reference_output("pathcheck", ["rt.csv", "--profile-out", "p.csv"],
                                       "p.csv", files={"rt.csv": CTX.rt_csv})
    CTX.mcap = reference_output("pathc", [os.path.join(REPO, "paths", "circle.yaml"), "--step",
                                          "0.5", "-q", "-o", "p.mcap"], "p.mcap")
    CTX.big_text = os.path.join(CTX.work, "big.yaml")
    with open(CTX.big_text, "wb") as f:
        line = b"# " + b"x" * 1021 + b"\n"
        f.write(b"commands:\n  - straight: {length_m: 1}\n")
        f.write(line * (65 * 1024))


def prepare_alias(case, cwd):
    if getattr(case, "alias", None) in ("symlink", "hardlink"):
        src = os.path.join(cwd, case.alias_target)
        dst = os.path.join(cwd, "alias")
        if case.alias == "symlink":
            os.symlink(case.alias_target, dst)
        else:
            os.link(src, dst)


def run_cases(cases, baselines, jobs):
    results = []
    with concurrent.futures.ThreadPoolExecutor(max_workers=jobs) as pool:
        futures = [pool.submit(execute_with_alias, c, baselines) for c in cases]
        for f in concurrent.futures.as_completed(futures):
            results.append(f.result())
    results.sort(key=lambda r: r[0].cid)
    return results


def execute_with_alias(case, baselines):
    if getattr(case, "alias", None):
        # write files, make the alias, then run (as execute does)
        cwd = os.path.join(CTX.cases_dir, "c%05d" % case.cid)
        os.makedirs(cwd)
        for name, data in case.files.items():
            with open(os.path.join(cwd, name), "wb") as f:
                f.write(data)
        prepare_alias(case, cwd)
        before = read_file(os.path.join(cwd, case.alias_target))
        argv = [os.path.join(CTX.bin, case.tool)] + case.args
        res = run_process(argv, cwd, timeout=CTX.timeout)
        defects = analyze(case, res, cwd, baselines)
        if read_file(os.path.join(cwd, case.alias_target)) != before:
            defects.append(Defect(case, "clobbered output", "the input %s was overwritten" %
                                  case.alias_target, res))
        if defects:
            save_repro(case, res, cwd, defects)
        shutil.rmtree(cwd, ignore_errors=True)
        return case, res, defects
    return execute(case, baselines)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--bin", required=True, help="folder with pathc, pathcheck, pathsim")
    ap.add_argument("--cases", type=int, default=None,
                    help="mutated inputs per mutation category (default 400; --quick: 40)")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--quick", action="store_true", help="a short run (about a minute)")
    ap.add_argument("--jobs", type=int, default=2, help="parallel runs (default 2)")
    ap.add_argument("--timeout", type=float, default=20.0, help="seconds per run (default 20)")
    ap.add_argument("--work", help="work folder (default: a new one under $TMPDIR)")
    ap.add_argument("--keep", action="store_true", help="keep the work folder")
    ap.add_argument("--only", help="comma-separated categories to run")
    args = ap.parse_args()
    n = args.cases if args.cases is not None else (25 if args.quick else 400)
    t0 = time.monotonic()
    default_dispositions()
    prepare(args)
    only = set(args.only.split(",")) if args.only else None
    want = lambda c: only is None or c in only

    def rng_for(name):
        return random.Random("%d/%s" % (args.seed, name))

    print("qpath reliability campaign: bin %s, seed %d, %d cases per mutation category%s" % (
        CTX.bin, args.seed, n, ", quick" if args.quick else ""))
    print("work folder: %s" % CTX.work)
    sys.stdout.flush()

    baselines = {}
    base_cases = []
    if want("script"):
        base_cases += script_baselines()
    if want("vehicle"):
        base_cases += vehicle_baselines()
    if want("path-csv"):
        base_cases += path_csv_baselines()
    if want("profile-csv"):
        base_cases += profile_baselines()
    cases = []
    gen = [("script", lambda: script_cases(rng_for("script"), n)),
           ("vehicle", lambda: vehicle_cases(rng_for("vehicle"), n)),
           ("path-csv", lambda: path_csv_cases(rng_for("path-csv"), n)),
           ("profile-csv", lambda: profile_cases(rng_for("profile-csv"), n)),
           ("flags", lambda: flag_cases(rng_for("flags"), args.quick)),
           ("inputs", lambda: input_cases(rng_for("inputs"), args.quick)),
           ("interactive", lambda: interactive_cases(rng_for("interactive"),
                                                     max(10, n // 4)))]
    for name, g in gen:
        if want(name):
            cases += g()
    cid = 0
    for _, c in base_cases:
        c.cid = cid
        cid += 1
    for c in cases:
        c.cid = cid
        cid += 1

    # the sequential scenarios in one thread, meanwhile the baselines and then all cases
    scenarios = []

    def run_scenarios():
        for name, fn in [("signals", scenario_signals), ("full-disk", scenario_full_disk),
                         ("folders", scenario_folders), ("two-writers", scenario_two_writers)]:
            if want(name):
                scenarios.append((name, fn(rng_for(name), args.quick)))
    scen_thread = threading.Thread(target=run_scenarios)
    scen_thread.start()
    try:
        with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
            futs = [pool.submit(execute, c, baselines, key) for key, c in base_cases]
            base_results = [f.result() for f in futs]
        results = run_cases(cases, baselines, args.jobs)
    finally:
        scen_thread.join()

    stats = collections.OrderedDict()
    all_defects = []
    for case, res, defects in base_results + results:
        s = stats.setdefault(case.category, {"runs": 0, "rc": collections.Counter(),
                                             "kinds": collections.Counter()})
        s["runs"] += 1
        if res.timed_out:
            s["rc"]["timeout"] += 1
        elif res.rc < 0:
            s["rc"]["sig"] += 1
        else:
            s["rc"][res.rc if res.rc in (0, 1, 2, 3) else "other"] += 1
        for d in defects:
            s["kinds"][d.kind] += 1
        all_defects += defects
    scen_notes = []
    for name, sc in scenarios:
        s = stats.setdefault(name, {"runs": 0, "rc": collections.Counter(),
                                    "kinds": collections.Counter()})
        s["runs"] += sc.runs
        s["rc"].update({k: v for k, v in sc.rc.items() if v})
        for d in sc.defects:
            s["kinds"][d.kind] += 1
        all_defects += sc.defects
        scen_notes += ["%s: %s" % (name, note) for note in sc.notes]

    with open(os.path.join(CTX.work, "runs.tsv"), "w") as log:
        log.write("cid\tcategory\ttool\texit\tseconds\tdefects\top\tcommand\n")
        for case, res, defects in base_results + results:
            log.write("%d\t%s\t%s\t%s\t%.3f\t%s\t%s\t%s\n" % (
                case.cid, case.category, case.tool, "timeout" if res.timed_out else res.rc,
                res.elapsed, ",".join(sorted({d.kind for d in defects})),
                case.op.replace("\t", " ")[:200], command_line(case)[:300]))
    report(stats, all_defects, scen_notes, time.monotonic() - t0)
    if not args.keep and not all_defects:
        shutil.rmtree(CTX.work, ignore_errors=True)
    else:
        shutil.rmtree(CTX.cases_dir, ignore_errors=True)
        shutil.rmtree(CTX.scen_dir, ignore_errors=True)
        print("\nall runs: %s" % os.path.join(CTX.work, "runs.tsv"))
        print("reproductions of the first defects of each kind: %s" % CTX.defects_dir)
    return 1 if all_defects else 0


KIND_COLUMNS = [("crash", "crash"), ("hang", "hang"), ("rejection not one line", "msg!1"),
                ("rejection without file:line:column", "noloc"),
                ("clobbered output", "clobb"), ("half-written output", "half"),
                ("temp file left", "temp"), ("nan/inf printed", "naninf"),
                ("invalid input accepted", "acc-inv"),
                ("valid variant rejected or changed", "rej-val"), ("other", "other")]


def report(stats, defects, notes, elapsed):
    known = {k for k, _ in KIND_COLUMNS}
    rc_cols = [0, 1, 2, 3, "sig", "timeout", "other"]
    head = ["category", "runs"] + ["rc%s" % c if isinstance(c, int) else c for c in rc_cols] + \
        [short for _, short in KIND_COLUMNS]
    rows = []
    total = ["TOTAL", 0] + [0] * (len(rc_cols) + len(KIND_COLUMNS))
    for cat, s in stats.items():
        row = [cat, s["runs"]] + [s["rc"].get(c, 0) for c in rc_cols]
        kinds = s["kinds"]
        other = sum(v for k, v in kinds.items() if k not in known)
        row += [kinds.get(k, 0) if k != "other" else other for k, _ in KIND_COLUMNS]
        rows.append(row)
        for i in range(1, len(row)):
            total[i] += row[i]
    rows.append(total)
    widths = [max(len(str(r[i])) for r in rows + [head]) for i in range(len(head))]
    print("\nSummary (counts of runs; defect columns count defective runs per kind):")
    fmt = "  ".join("{:<%d}" % widths[0] if i == 0 else "{:>%d}" % widths[i]
                    for i in range(len(head)))
    print(fmt.format(*head))
    for r in rows:
        print(fmt.format(*r))
    print("(msg!1: rejection not exactly one line; noloc: no file:line:column; clobb: existing "
          "target changed by a failed run; half: incomplete output; temp: .NAME.XXXXXX left; "
          "acc-inv: invalid input accepted; rej-val: valid variant rejected or changed; other: "
          "%s)" % ", ".join(sorted({d.kind for d in defects} - known) or ["-"]))
    for note in notes:
        print("note: " + note)
    groups = collections.OrderedDict()
    for d in defects:
        groups.setdefault(d.signature(), []).append(d)
    print("\n%d defective findings in %d distinct signatures (%.0f s):" % (
        len(defects), len(groups), elapsed))
    for sig, ds in sorted(groups.items(), key=lambda kv: (kv[0][0], kv[0][2], kv[0][1])):
        d = ds[0]
        cmd = getattr(d, "cmd", None) or command_line(d.case)
        print("- [%s] %s / %s x%d: %s" % (sig[0], sig[2], sig[1], len(ds), d.detail[:300]))
        print("    e.g. %s   (%s)" % (cmd[:400], d.case.op[:200] if d.case.cid >= 0 else ""))
        if d.case.cid >= 0:
            print("    repro: %s/c%05d" % (CTX.defects_dir, d.case.cid))


def cleanup_mounts():
    for m in list(getattr(CTX, "mounts", [])):
        umount(m)


if __name__ == "__main__":
    try:
        sys.exit(main())
    finally:
        cleanup_mounts()
