"""Animation of a case's shear run (the paper's SM movies).

The command line of analysis.figures.animate (python3 -m analysis animate).
"""
import argparse
import json
import sys

from ..figures.animate import AnimationError, animate_case


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python3 -m analysis animate",
                                 description="MP4 (or GIF) of a case's shear run from shear.dump and shear.csv.")
    ap.add_argument("case", help="case directory")
    ap.add_argument("--out", help="output file (default CASE/shear.mp4, or .gif without ffmpeg)")
    ap.add_argument("--frames", type=int, default=200, help="at most this many frames (default 200)")
    ap.add_argument("--fps", type=float, default=12.0)
    ap.add_argument("--width", type=int, default=1280, help="width in pixels (default 1280)")
    ap.add_argument("--format", choices=["mp4", "gif"], help="default: from --out, else mp4 if ffmpeg exists")
    ap.add_argument("--from-strain", type=float, help="only the frames at shear strain >= this")
    ap.add_argument("--quiet", action="store_true", help="no progress lines")
    args = ap.parse_args(argv)
    if args.frames < 1:
        ap.error("--frames must be >= 1")
    try:
        info = animate_case(args.case, out=args.out, n_frames=args.frames, fps=args.fps, width_px=args.width,
                            fmt=args.format, progress=not args.quiet, from_strain=args.from_strain)
    except AnimationError as exc:
        print(f"animate: {exc}", file=sys.stderr)
        return 1
    print(json.dumps(info, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
