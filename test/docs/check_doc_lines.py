#!/usr/bin/python3
"""Runs the shell command blocks of README.md and docs/*.md as written.

The convention (docs/architecture.md, "Commands in the docs"): every shell
block (a ```bash/```sh/```shell/```console fence, or an indented or unlabelled
block whose lines start with a command such as `omni` or `make`) has, on the
lines just before it, one or more markers:

  <!-- doc-test -->                      run every line
  <!-- doc-test: skip (REASON) -->       run nothing (installs, hardware, ROS with a display, minutes)
  <!-- doc-test: skip-line TEXT (REASON) -->  do not run the lines that contain TEXT
  <!-- doc-test: setup COMMAND -->       run COMMAND first (a file the text assumes the user has)
  <!-- doc-test: pty EXAMPLE -->         the first line a background job (`cmd &`) prints is a
                                         pty path; it stands for EXAMPLE in the lines after
  <!-- doc-test: timeout SECONDS -->     per-line limit (default 60 s)

An unmarked shell block fails the check, so a new page cannot skip silently.
Lines run one at a time (a `\\` continuation or a here-document is one line)
with `bash -o pipefail -c`, in a temporary directory holding a copy of
config/ and scripts/ and links to the install tree and firmware/, with the install tree's
`omni` first on PATH; each must exit 0 within its limit. Background jobs are
killed (their process group, SIGTERM then SIGKILL) at the end of the block.

usage: check_doc_lines.py --repo DIR --bin DIR [--markers-only] [FILE.md ...]
"""

import argparse
import glob
import os
import re
import select
import shutil
import signal
import subprocess
import sys
import tempfile
import time

SHELL_INFO = {"bash", "sh", "shell", "console"}
# First words that make an unlabelled block a shell block.
COMMAND_RE = re.compile(
    r"^\s*(\$ )?((omni|make|source|roslaunch|rosrun|rostopic|rosservice|rosparam|rosbag|colcon|"
    r"cmake|ctest|sudo|apt-get|apt|git|python3|sed|cd|export)(\s|$)|"
    r"(scripts|firmware|fuzz|install|build|bench|test|/tmp|\.)/\S)")
MARKER_RE = re.compile(r"^\s*<!--\s*doc-test(?::\s*(.*?))?\s*-->\s*$")
DEFAULT_TIMEOUT_S = 60.0


class Block:
    def __init__(self, path, line, lines, shell):
        self.path, self.line, self.lines, self.shell = path, line, lines, shell
        self.markers = []  # (line number, text after "doc-test:", or "" for plain)

    def where(self):
        return "%s:%d" % (self.path, self.line)


def is_command_block(lines):
    return any(COMMAND_RE.match(l) for l in lines)


def read_blocks(path):
    """The code blocks of a Markdown file with the doc-test markers before each."""
    text = open(path, encoding="utf-8").read().split("\n")
    blocks, i = [], 0
    while i < len(text):
        line = text[i]
        fence = re.match(r"^(```+|~~~+)\s*([\w+-]*)", line)
        if fence:
            j = i + 1
            while j < len(text) and not text[j].startswith(fence.group(1)):
                j += 1
            body = text[i + 1:j]
            info = fence.group(2).lower()
            shell = info in SHELL_INFO or (info == "" and is_command_block(body))
            blocks.append(Block(path, i + 1, body, shell))
            i = j + 1
            continue
        if line.startswith("    ") and line.strip() and (i == 0 or not text[i - 1].strip()):
            j = i
            while j < len(text) and (text[j].startswith("    ") or not text[j].strip()):
                j += 1
            body = [l[4:] for l in text[i:j]]
            while body and not body[-1].strip():
                body.pop()
            blocks.append(Block(path, i + 1, body, is_command_block(body)))
            i = j
            continue
        i += 1
    for b in blocks:
        k = b.line - 2  # the line before the block, 0-based
        while k >= 0 and not text[k].strip():
            k -= 1
        while k >= 0 and MARKER_RE.match(text[k]):
            b.markers.insert(0, (k + 1, MARKER_RE.match(text[k]).group(1) or ""))
            k -= 1
    return blocks


class Plan:
    """What the markers of one block ask for."""

    def __init__(self, block):
        self.run, self.skip_reason = False, None
        self.skip_lines, self.setup, self.pty = [], [], None
        self.timeout_s = DEFAULT_TIMEOUT_S
        self.errors = []
        for line, m in block.markers:
            where = "%s:%d" % (block.path, line)
            skip = re.match(r"^skip\s*\((.+)\)$", m)
            skip_line = re.match(r"^skip-line\s+(.+?)\s*\((.+)\)$", m)
            if m == "":
                self.run = True
            elif skip:
                self.skip_reason = skip.group(1)
            elif skip_line:
                self.skip_lines.append([skip_line.group(1), skip_line.group(2), 0])
            elif m.startswith("setup "):
                self.setup.append(m[len("setup "):])
            elif m.startswith("pty "):
                self.pty = m[len("pty "):].strip()
            elif re.match(r"^timeout\s+\d+(\.\d+)?$", m):
                self.timeout_s = float(m.split()[1])
            else:
                self.errors.append("%s: unknown doc-test marker '%s'" % (where, m))
        if self.run == (self.skip_reason is not None):
            self.errors.append("%s: shell block needs exactly one of <!-- doc-test --> and "
                               "<!-- doc-test: skip (REASON) --> before it "
                               "(docs/architecture.md, \"Commands in the docs\")" % block.where())


def command_units(block):
    """(line number, command) per command: continuations and here-documents joined."""
    units, i, lines = [], 0, block.lines
    while i < len(lines):
        start, cmd = i, lines[i]
        i += 1
        while cmd.endswith("\\") and i < len(lines):
            cmd += "\n" + lines[i]
            i += 1
        here = re.search(r"<<-?\s*'?\"?(\w+)'?\"?", cmd)
        if here:
            while i < len(lines) and lines[i].strip() != here.group(1):
                cmd += "\n" + lines[i]
                i += 1
            if i < len(lines):
                cmd += "\n" + lines[i]
                i += 1
        if cmd.strip() and not cmd.strip().startswith("#"):
            units.append((block.line + 1 + start, cmd))
    return units


BACKGROUND_RE = re.compile(r"(?<![&|])&\s*(#.*)?$")


def first_line(proc, timeout_s):
    """The first stdout line of a background job, or None."""
    deadline, got = time.monotonic() + timeout_s, b""
    while b"\n" not in got and time.monotonic() < deadline:
        ready, _, _ = select.select([proc.stdout], [], [], 0.2)
        if ready:
            chunk = os.read(proc.stdout.fileno(), 4096)
            if not chunk:
                break
            got += chunk
    return got.split(b"\n")[0].decode().strip() if b"\n" in got else None


def stop_jobs(jobs):
    for proc in jobs:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGTERM)
    for proc in jobs:
        try:
            proc.wait(timeout=5)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()


def run_block(block, plan, cwd, env):
    """Runs the block's lines; returns a list of failure messages."""
    failures, jobs, pty = [], [], None
    units = [(block.line, s) for s in plan.setup] + command_units(block)
    try:
        for line, cmd in units:
            skipped = [s for s in plan.skip_lines if s[0] in cmd]
            for s in skipped:
                s[2] += 1
            if skipped:
                print("  skip %s:%d  %s  (%s)" % (block.path, line, cmd.split("\n")[0],
                                                   skipped[0][1]))
                continue
            if plan.pty and pty:
                cmd = cmd.replace(plan.pty, pty)
            t0 = time.monotonic()
            bg = BACKGROUND_RE.search(cmd)
            if bg:
                proc = subprocess.Popen(["bash", "-c", cmd[:bg.start()]], cwd=cwd, env=env,
                                        stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                                        start_new_session=True)
                jobs.append(proc)
                if plan.pty:
                    pty = first_line(proc, plan.timeout_s)
                    if not pty:
                        failures.append("%s:%d: `%s` printed no first line" %
                                        (block.path, line, cmd))
                        break
                print("  bg   %s:%d  %s" % (block.path, line, cmd.split("\n")[0]))
                continue
            try:
                r = subprocess.run(["bash", "-o", "pipefail", "-c", cmd], cwd=cwd, env=env,
                                   stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                   stdin=subprocess.DEVNULL, timeout=plan.timeout_s)
                code, out = r.returncode, r.stdout.decode(errors="replace")
            except subprocess.TimeoutExpired as e:
                code, out = "timeout %g s" % plan.timeout_s, (e.stdout or b"").decode(
                    errors="replace")
            print("  %s %s:%d  %s  (%.1f s)" % ("ok  " if code == 0 else "FAIL", block.path,
                                                line, cmd.split("\n")[0],
                                                time.monotonic() - t0))
            if code != 0:
                tail = "\n".join(out.rstrip().split("\n")[-15:])
                failures.append("%s:%d: `%s` exited %s:\n%s" % (block.path, line, cmd, code, tail))
    finally:
        stop_jobs(jobs)
    for text, _, used in plan.skip_lines:
        if used == 0:
            failures.append("%s: skip-line '%s' matches no line of the block" %
                            (block.where(), text))
    return failures


def make_sandbox(repo, bin_dir):
    """A temporary directory with what the docs' relative paths name."""
    tmp = tempfile.mkdtemp(prefix="omni_doc_lines_")
    for d in ("config", "scripts"):
        shutil.copytree(os.path.join(repo, d), os.path.join(tmp, d))
    install_root = os.path.normpath(os.path.join(bin_dir, "..", "..", ".."))
    os.symlink(install_root, os.path.join(tmp, "install"))
    # firmware/run_qemu.sh and the image `make firmware` built (firmware/build).
    os.symlink(os.path.join(repo, "firmware"), os.path.join(tmp, "firmware"))
    return tmp


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--repo", required=True, help="the source tree (README.md, docs/)")
    ap.add_argument("--bin", required=True, help="directory of the installed omni")
    ap.add_argument("--markers-only", action="store_true",
                    help="check that every shell block is marked; run nothing")
    ap.add_argument("files", nargs="*", help="Markdown files (default README.md docs/*.md)")
    args = ap.parse_args()
    repo = os.path.abspath(args.repo)
    files = args.files or ["README.md"] + sorted(
        os.path.relpath(p, repo) for p in glob.glob(os.path.join(repo, "docs", "*.md")))
    env = dict(os.environ)
    env["PATH"] = os.path.abspath(args.bin) + os.pathsep + env.get("PATH", "/usr/bin:/bin")
    errors, ran, skipped = [], 0, 0
    sandbox = None if args.markers_only else make_sandbox(repo, os.path.abspath(args.bin))
    try:
        for f in files:
            for b in read_blocks(os.path.join(repo, f)):
                b.path = f
                if not b.shell:
                    if b.markers:
                        errors.append("%s: doc-test marker before a block that is not a "
                                      "shell block" % b.where())
                    continue
                plan = Plan(b)
                if plan.errors:
                    errors += plan.errors
                    continue
                if plan.skip_reason is not None:
                    skipped += 1
                    print("skip %s  (%s)" % (b.where(), plan.skip_reason))
                    continue
                ran += 1
                if not args.markers_only:
                    print("run  %s" % b.where())
                    errors += run_block(b, plan, sandbox, env)
    finally:
        if sandbox:
            shutil.rmtree(sandbox, ignore_errors=True)
    for e in errors:
        print("doc lines: " + e, file=sys.stderr)
    print("doc lines: %d blocks %s, %d skipped, %d failures" %
          (ran, "marked to run" if args.markers_only else "run", skipped, len(errors)))
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
