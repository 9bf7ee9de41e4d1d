#!/usr/bin/python3
"""Opens a demcal report page in headless Debian chromium and checks what a reader sees (issue 8).

chromium --headless --dump-dom loads the page (from a file: no network), runs its scripts and
prints the DOM after load. The check: chromium reports no uncaught script error on its console
log and the page's own error trap (#js-errors) is empty; the load handler ran (body
data-ready="yes"); the points table has the expected rows; the page holds at least N inline
SVG plots, each with axis labels; with --sort COL the rows come out in that column's order
(the sorting script ran); with --targets the calibration's targets table is there.
With --screenshot FILE it also writes a PNG of the page.

Usage: check_report.py REPORT.html --rows N [--min-svgs N] [--sort COL] [--targets] [--screenshot F]
CI runs as root: chromium needs --no-sandbox there.
"""
import argparse
import html.parser
import os
import shutil
import subprocess
import sys
import tempfile


def fail(message):
    print("check_report: " + message, file=sys.stderr)
    sys.exit(1)


class Dom(html.parser.HTMLParser):
    def __init__(self):
        super().__init__()
        self.stack = []
        self.body = {}
        self.errors_text = None
        self.tables = {}     # id -> list of rows (list of cell texts)
        self.svgs = 0
        self.svg_texts = []
        self._table = None
        self._row = None
        self._cell = None
        self._in_errors = False
        self._svg_depth = 0

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "body":
            self.body = a
        if tag == "div" and a.get("id") == "js-errors":
            self._in_errors = True
            self.errors_text = ""
        if tag == "table" and a.get("id"):
            self._table = a["id"]
            self.tables[self._table] = []
        if tag == "tr" and self._table is not None and self.stack and "tbody" in self.stack:
            self._row = []
        if tag in ("td",) and self._row is not None:
            self._cell = ""
        if tag == "svg":
            self.svgs += 1
            self._svg_depth += 1
            self.svg_texts.append("")
        self.stack.append(tag)

    def handle_endtag(self, tag):
        if tag == "div" and self._in_errors:
            self._in_errors = False
        if tag == "td" and self._row is not None and self._cell is not None:
            self._row.append(self._cell.strip())
            self._cell = None
        if tag == "tr" and self._row is not None:
            self.tables[self._table].append(self._row)
            self._row = None
        if tag == "table":
            self._table = None
        if tag == "svg":
            self._svg_depth -= 1
        while self.stack:
            if self.stack.pop() == tag:
                break

    def handle_data(self, data):
        if self._in_errors:
            self.errors_text += data
        if self._cell is not None:
            self._cell += data
        if self._svg_depth > 0:
            self.svg_texts[-1] += data


def chromium():
    for name in ("chromium", "chromium-browser", "google-chrome"):
        path = shutil.which(name)
        if path:
            return path
    fail("no chromium (install Debian's chromium: scripts/install-deps.sh)")


def run_browser(args, profile):
    command = [chromium(), "--headless", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
               "--no-first-run", "--user-data-dir=" + profile, "--enable-logging=stderr", "--v=0",
               "--virtual-time-budget=5000"] + args
    return subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=120, text=True)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("report")
    ap.add_argument("--rows", type=int, required=True)
    ap.add_argument("--min-svgs", type=int, default=1)
    ap.add_argument("--sort", type=int)
    ap.add_argument("--targets", action="store_true")
    ap.add_argument("--screenshot")
    args = ap.parse_args()
    url = "file://" + os.path.abspath(args.report)
    if args.sort is not None:
        url += "#sort=%d" % args.sort
    with tempfile.TemporaryDirectory(prefix="demcal-chromium-") as profile:
        r = run_browser(["--dump-dom", url], profile)
        if r.returncode != 0:
            fail("chromium exited with %d: %s" % (r.returncode, r.stderr[-2000:]))
        for line in r.stderr.splitlines():
            if "CONSOLE" in line and ("Uncaught" in line or "Error" in line):
                fail("script error on the console: " + line)
        dom = Dom()
        dom.feed(r.stdout)
        if args.screenshot:
            s = run_browser(["--screenshot=" + os.path.abspath(args.screenshot), "--window-size=1280,1800",
                             "--hide-scrollbars", url], profile)
            if s.returncode != 0 or not os.path.isfile(args.screenshot):
                fail("chromium wrote no screenshot: " + s.stderr[-2000:])
    if dom.errors_text is None:
        fail("no #js-errors element: is this a demcal report?")
    if dom.errors_text.strip():
        fail("the page caught script errors: " + dom.errors_text.strip())
    if dom.body.get("data-ready") != "yes":
        fail("the load handler did not run (body data-ready=%r)" % dom.body.get("data-ready"))
    rows = dom.tables.get("points")
    if rows is None:
        fail("no points table")
    if len(rows) != args.rows:
        fail("points table has %d rows, expected %d" % (len(rows), args.rows))
    if dom.svgs < args.min_svgs:
        fail("%d inline SVG plots, expected at least %d" % (dom.svgs, args.min_svgs))
    for i, text in enumerate(dom.svg_texts):
        if "[" not in text and "evaluation" not in text:
            fail("SVG plot %d has no axis label with a unit" % i)
    if args.sort is not None:
        key = []
        for row in rows:
            cell = row[args.sort] if args.sort < len(row) else ""
            try:
                key.append(float(cell))
            except ValueError:
                key.append(cell)
        if key != sorted(key, key=lambda k: (isinstance(k, str), k)):
            fail("rows are not sorted by column %d: %s" % (args.sort, key))
    if args.targets and not any(k.startswith("targets-") and v for k, v in dom.tables.items()):
        fail("no calibration targets table with rows")
    print("check_report: %s loads without script errors: %d points rows, %d inline SVG plots%s" %
          (args.report, len(rows), dom.svgs, ", sorted by column %d" % args.sort if args.sort is not None else ""))


if __name__ == "__main__":
    main()
