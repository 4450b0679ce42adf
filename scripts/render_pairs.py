#!/usr/bin/env python3
"""Two corral logs opened in the Foxglove web app back to back, in alternating order: time to full render (#51's measure).

    python3 scripts/render_pairs.py APP_DIR SITE_DIR A.mcap:A.json B.mcap:B.json [--pairs 6] [--seek-s 20] [--window-s 100]

APP_DIR holds node_modules with puppeteer-core (CHROME must name a Chromium
headless shell); SITE_DIR is the Foxglove web build (index.html and its
assets) with the logs and layouts (`corral layout WORLD`) copied in. Both
are set up outside the project (the open-source Foxglove Studio 1.48 web
build, npm @foxglove/studio-base). This script serves SITE_DIR with range
requests on a free local port, then for each pair opens A and B (B first in
every other pair) through scripts/foxglove_render_time.mjs, each in a fresh
browser after a deep-link seek to --seek-s, and prints each pair's times,
B/A per pair and the median of the pairs' ratios.
"""
import argparse
import http.server
import json
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import threading
from pathlib import Path

HERE = Path(__file__).resolve().parent


class RangeHandler(http.server.SimpleHTTPRequestHandler):
    """Static files with single byte ranges, as Foxglove's remote-file source reads them."""

    def send_head(self):
        wanted = self.headers.get("Range")
        path = self.translate_path(self.path)
        if not wanted or not os.path.isfile(path):
            return super().send_head()
        m = re.match(r"bytes=(\d*)-(\d*)", wanted)
        size = os.path.getsize(path)
        start = int(m.group(1)) if m.group(1) else size - int(m.group(2))
        end = int(m.group(2)) if m.group(1) and m.group(2) else size - 1
        end = min(end, size - 1)
        f = open(path, "rb")
        f.seek(start)
        self.send_response(206)
        self.send_header("Content-Type", self.guess_type(path))
        self.send_header("Content-Range", f"bytes {start}-{end}/{size}")
        self.send_header("Content-Length", str(end - start + 1))
        self.end_headers()
        self.remaining = end - start + 1
        return f

    def copyfile(self, source, destination):
        remaining = getattr(self, "remaining", None)
        self.remaining = None
        try:
            if remaining is None:
                return super().copyfile(source, destination)
            while remaining > 0:
                block = source.read(min(remaining, 1 << 20))
                if not block:
                    break
                destination.write(block)
                remaining -= len(block)
        except (BrokenPipeError, ConnectionResetError):
            pass  # Foxglove drops a stream when it wants another range

    def end_headers(self):
        self.send_header("Accept-Ranges", "bytes")
        self.send_header("Access-Control-Allow-Origin", "*")
        self.send_header("Access-Control-Expose-Headers", "Accept-Ranges, Content-Range, Content-Length")
        super().end_headers()

    def log_message(self, *args):
        pass


def rfc3339(seconds):
    whole, frac = divmod(round(seconds * 1e9), 10**9)
    return f"1970-01-01T00:{whole // 60:02d}:{whole % 60:02d}.{frac:09d}Z".replace(":", "%3A")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("app_dir")
    parser.add_argument("site_dir")
    parser.add_argument("first", help="LOG.mcap:LAYOUT.json inside SITE_DIR (the reference, A)")
    parser.add_argument("second", help="LOG.mcap:LAYOUT.json inside SITE_DIR (B)")
    parser.add_argument("--pairs", type=int, default=6)
    parser.add_argument("--seek-s", type=float, default=20.0)
    parser.add_argument("--window-s", type=float, default=100.0)
    args = parser.parse_args()
    if not os.environ.get("CHROME"):
        sys.exit("render_pairs.py: CHROME is not set (the Chromium headless shell to drive)")
    site = Path(args.site_dir)
    for item in (args.first, args.second):
        for name in item.split(":"):
            if not (site / name).is_file():
                sys.exit(f"render_pairs.py: {site / name}: no such file")
    handler = lambda *a, **k: RangeHandler(*a, directory=str(site), **k)  # noqa: E731
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    base = f"http://127.0.0.1:{server.server_address[1]}"
    # The timing script resolves puppeteer-core from the folder it sits in.
    script = Path(args.app_dir) / "foxglove_render_time.mjs"
    shutil.copy(HERE / "foxglove_render_time.mjs", script)
    scratch = Path(tempfile.mkdtemp(prefix="render-pairs-"))

    def full_render_s(item, tag):
        log, layout = item.split(":")
        url = (f"{base}/index.html?layoutId=sim&ds=remote-file&ds.url={base}/{log}"
               f"&layoutFile={layout}&time={rfc3339(args.seek_s)}")
        out = scratch / f"{tag}.json"
        subprocess.run(["node", str(script), url, str(args.window_s), str(out)], check=True,
                       cwd=args.app_dir, capture_output=True, text=True)
        return json.loads(out.read_text())["full_render_s"]

    rows = []
    for k in range(args.pairs):
        order = [("a", args.first), ("b", args.second)]
        if k % 2:
            order.reverse()
        times = {name: full_render_s(item, f"pair{k}-{name}") for name, item in order}
        ratio = times["b"] / times["a"] if times["a"] and times["b"] else None
        rows.append((times["a"], times["b"], ratio))
        print(f"pair {k + 1} ({'B first' if k % 2 else 'A first'}): A {times['a']} s, B {times['b']} s, "
              f"B/A {ratio:.2f}" if ratio else f"pair {k + 1}: a panel never settled", flush=True)
    ratios = [r for _, _, r in rows if r]
    print(f"A {args.first}, B {args.second}: seek to {args.seek_s:g} s, {args.window_s:g} s window, {len(rows)} pairs")
    print("| pair | A full render (s) | B full render (s) | B/A |")
    print("| --- | --- | --- | --- |")
    for k, (a, b, r) in enumerate(rows):
        print(f"| {k + 1} | {a} | {b} | {r:.2f} |" if r else f"| {k + 1} | {a} | {b} | - |")
    if ratios:
        print(f"median B/A {statistics.median(ratios):.2f} over {len(ratios)} pairs; details in {scratch}")
    server.shutdown()


if __name__ == "__main__":
    main()
