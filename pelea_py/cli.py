"""The ``pelea`` command: compile use cases and run them (stands in for the ros2 CLI)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from compiler import ModelError, compile_file
from compiler.output import write_outputs
from compiler.pipeline import TARGETS


def _compile(args: argparse.Namespace) -> int:
    try:
        compiled = compile_file(args.model, target=args.target, problem=args.problem)
        written = write_outputs(Path(args.output), compiled.files)
    except ModelError as error:
        print(error, file=sys.stderr)
        return 2
    except OSError as error:
        print(f"{args.output}: cannot write the output: {error.strerror}", file=sys.stderr)
        return 2
    kept = sorted(set(compiled.files) - set(written))
    print(f"{args.model}: {args.target} target -> {args.output}/ ({', '.join(written)})")
    if kept:
        print(f"kept your edited {', '.join(kept)} (delete them to regenerate)")
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="pelea", description=__doc__)
    commands = parser.add_subparsers(dest="command", required=True)
    compile_cmd = commands.add_parser("compile", help="compile a use-case model (XML) into PDDL")
    compile_cmd.add_argument("model", help="the use-case model file (.xml)")
    compile_cmd.add_argument("-o", "--output", required=True, help="output folder")
    compile_cmd.add_argument("--target", choices=TARGETS, default="numeric", help="PDDL flavour (default: numeric)")
    compile_cmd.add_argument("--problem", help="compile only this problem of the model")
    compile_cmd.set_defaults(handler=_compile)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    return args.handler(args)


if __name__ == "__main__":
    sys.exit(main())
