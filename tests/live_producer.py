#!/usr/bin/env python3
"""A live producer for tests/live_pipe.sh and live_realtime.sh: frames as raw float32 x y z per
vertex on stdout.

  live_producer.py convert FOLDER OUT.raw [--pc2 OUT.pc2] [--passes N]
      the OBJ frames of FOLDER (natural order) as raw float32 frames, and the same floats as a
      PC2 point cache (for the whole-file encode to compare with); --passes N writes them N times,
      forwards then backwards and so on, a longer take with no cut where one pass meets the next
  live_producer.py feed RAW --vertices V --watch FILE [--hold-at K] [--timeout S] [--fps F] [--report OUT]
      writes RAW's frames to stdout one by one; before frame K it waits (at most S seconds) until
      FILE, the decoder's output at the end of the pipe, holds a whole frame, and fails with exit
      status 3 if it never does. --fps paces the frames as a capture would. --report writes how
      many frames had been written when the first decoded frame came out, and when; the delays,
      in frames and in seconds; and per frame the seconds (since frame 0 went in) at which it went
      in and at which its decoded frame came out, and when its write ended: lines "frame K IN OUT
      WRITTEN". With --fps a frame goes in when the capture makes it, K / F, even if a full pipe
      holds its write back (WRITTEN is then later).
Standard library only, so that it runs wherever the tools do.
"""
import argparse
import os
import re
import struct
import sys
import threading
import time


def natural_key(name):
    return [int(t) if t.isdigit() else t for t in re.split(r"(\d+)", name)]


def convert(args):
    names = sorted((n for n in os.listdir(args.folder) if n.endswith(".obj")), key=natural_key)
    frames = []
    for name in names:
        values = []
        with open(os.path.join(args.folder, name)) as f:
            for line in f:
                if line.startswith("v "):
                    values.extend(float(x) for x in line.split()[1:4])
        frames.append(struct.pack("<%df" % len(values), *values))
    take = []
    for p in range(args.passes):
        take.extend(frames if p % 2 == 0 else frames[::-1])
    frames = take
    with open(args.out, "wb") as f:
        f.write(b"".join(frames))
    if args.pc2:
        vertices = len(frames[0]) // 12
        with open(args.pc2, "wb") as f:  # NOTES.md: PC2's 32-byte header, then the same floats
            f.write(b"POINTCACHE2\0" + struct.pack("<iiffi", 1, vertices, 0.0, 1.0, len(frames)))
            f.write(b"".join(frames))


def feed(args):
    frame_bytes = args.vertices * 12
    data = open(args.raw, "rb").read()
    count = len(data) // frame_bytes
    written = 0
    first_output = {}  # frames written and seconds since frame 0 when the first decoded frame came out
    started = time.monotonic()
    stop = threading.Event()

    def output_frames():
        try:
            return os.path.getsize(args.watch) // frame_bytes
        except OSError:
            return 0

    lock = threading.Lock()  # `written` and the first output's record move together

    def output_seen():
        with lock:
            if output_frames() < 1:
                return False
            first_output.setdefault("frames_written", written)
            first_output.setdefault("seconds", time.monotonic() - started)
            return True

    appeared = []  # [k]: frames written when decoded frame k came out
    came_out = []  # [k]: seconds since frame 0 went in when decoded frame k came out
    # [t]: seconds since frame 0 went in when frame t went in: with --fps, when a capture made it (a
    # pipe that is full delays the write, not the capture); else when it had been written.
    went_in = [None] * count
    written_at = [None] * count  # [t]: seconds since frame 0 went in when frame t had been written

    def watch():
        while not stop.is_set():
            output_seen()
            with lock:
                now = time.monotonic() - started
                while len(appeared) < min(output_frames(), count):
                    appeared.append(written)
                    came_out.append(now)
            if len(appeared) == count:
                return
            time.sleep(0.001)

    watcher = threading.Thread(target=watch, daemon=True)
    watcher.start()
    out = sys.stdout.buffer
    for t in range(count):
        if t == args.hold_at:
            deadline = time.monotonic() + args.timeout
            while not output_seen() and time.monotonic() < deadline:
                time.sleep(0.002)
            if not output_seen():
                stop.set()
                print(f"live_producer: no decoded frame came out before frame {t} was written "
                      f"(waited {args.timeout} s)", file=sys.stderr)
                sys.exit(3)
        if args.fps > 0:
            time.sleep(max(0.0, started + t / args.fps - time.monotonic()))
        out.write(data[t * frame_bytes:(t + 1) * frame_bytes])
        out.flush()
        with lock:
            written = t + 1
            written_at[t] = time.monotonic() - started
            went_in[t] = t / args.fps if args.fps > 0 else written_at[t]
    out.flush()
    # The end of the input, now: closing sys.stdout would leave fd 1 open (Python opened it with
    # closefd=False), and the encoder would code its last frames only when this script exits.
    # /dev/null in its place closes the pipe and keeps fd 1 valid for the exit's flush.
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, 1)
    os.close(devnull)
    watcher.join(timeout=args.timeout)
    stop.set()
    if args.report:
        with open(args.report, "w") as f:
            # A frame's delay: the frames written after it by the time it came out.
            delays = [w - (k + 1) for k, w in enumerate(appeared)]
            seconds = [out_s - went_in[k] for k, out_s in enumerate(came_out)]
            f.write("frames_written_at_first_output %s\nseconds_at_first_output %s\nframes %d\n"
                    "largest_delay_frames %s\nmedian_delay_frames %s\n"
                    "largest_delay_seconds %s\nmedian_delay_seconds %s\n" %
                    (first_output.get("frames_written", "none"), first_output.get("seconds", "none"), count,
                     max(delays) if delays else "none",
                     sorted(delays)[len(delays) // 2] if delays else "none",
                     "%.3f" % max(seconds) if seconds else "none",
                     "%.3f" % sorted(seconds)[len(seconds) // 2] if seconds else "none"))
            for k, out_s in enumerate(came_out):
                f.write("frame %d %.3f %.3f %.3f\n" % (k, went_in[k], out_s, written_at[k]))


def main():
    parser = argparse.ArgumentParser()
    sub = parser.add_subparsers(dest="command", required=True)
    c = sub.add_parser("convert")
    c.add_argument("folder")
    c.add_argument("out")
    c.add_argument("--pc2")
    c.add_argument("--passes", type=int, default=1)
    f = sub.add_parser("feed")
    f.add_argument("raw")
    f.add_argument("--vertices", type=int, required=True)
    f.add_argument("--watch", required=True)
    f.add_argument("--hold-at", type=int, default=-1)
    f.add_argument("--timeout", type=float, default=120)
    f.add_argument("--fps", type=float, default=0)
    f.add_argument("--report")
    args = parser.parse_args()
    convert(args) if args.command == "convert" else feed(args)


if __name__ == "__main__":
    main()
