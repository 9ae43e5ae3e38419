"""``python -m skill_robot``: the skill robot's action servers and sensor topics, until Ctrl-C or SIGTERM.

Example: ``python -m skill_robot --name nao --zone entrance --person p1 --leave p1@play_motion#1``;
a table of blocks: ``--person child --block a=table --block c=a --block b=table --topple a@manipulate#3``.
"""

from __future__ import annotations

import argparse
import sys

from skill_robot.world import TABLE, Script, World, goal_ref


def _pair(text: str) -> tuple[str, float]:
    skill, _, seconds = text.partition("=")
    return goal_ref(skill)[0], float(seconds)


def parse(argv: list[str]) -> World:
    parser = argparse.ArgumentParser(prog="python -m skill_robot", description=__doc__.splitlines()[0])
    parser.add_argument("--name", default="robot", help="the robot's id on the placements topic")
    parser.add_argument("--zone", default="entrance", help="the zone the robot starts in")
    parser.add_argument("--person", action="append", default=[], metavar="ID[=ZONE]",
                        help="a person in the world (in the robot's zone unless =ZONE)")
    parser.add_argument("--duration", type=float, default=0.2, help="seconds each goal takes (default 0.2)")
    parser.add_argument("--skill-duration", action="append", default=[], metavar="SKILL=SECONDS")
    parser.add_argument("--fail", action="append", default=[], metavar="SKILL[#N]", help="the Nth goal of SKILL aborts")
    parser.add_argument("--hang", action="append", default=[], metavar="SKILL[#N]",
                        help="the Nth goal of SKILL never ends until it is cancelled")
    parser.add_argument("--leave", action="append", default=[], metavar="PERSON@SKILL[#N]",
                        help="PERSON leaves when the Nth goal of SKILL starts")
    parser.add_argument("--block", action="append", default=[], metavar="ID=UNDER",
                        help="a block on the table, resting on 'table' or on a block given before it")
    parser.add_argument("--topple", action="append", default=[], metavar="BLOCK@SKILL[#N]",
                        help="BLOCK and all above it fall to the table when the Nth goal of SKILL starts")
    parser.add_argument("--return-after", type=float, default=1.0, help="seconds before a person who left comes back")
    parser.add_argument("--namespace", default="", help="put the servers and topics under /NAMESPACE (one robot of several)")
    args = parser.parse_args(argv)
    try:
        leave = {}
        for text in args.leave:
            person, at, ref = text.partition("@")
            if not at or not person:
                raise ValueError(f"--leave {text}: write PERSON@SKILL[#N], like p1@play_motion#1")
            leave[goal_ref(ref)] = person
        blocks = _blocks(args.block)
        topple = {}
        for text in args.topple:
            block, at, ref = text.partition("@")
            if not at or block not in blocks:
                raise ValueError(f"--topple {text}: write BLOCK@SKILL[#N] with a block given by --block, like a@manipulate#2")
            topple[goal_ref(ref)] = block
        script = Script(args.duration, dict(_pair(t) for t in args.skill_duration), {goal_ref(t) for t in args.fail},
                        {goal_ref(t) for t in args.hang}, leave, topple, args.return_after)
    except ValueError as error:
        parser.error(str(error))
    persons = {}
    for text in args.person:
        person, _, zone = text.partition("=")
        persons[person] = zone or args.zone
    if args.namespace and not args.namespace.replace("_", "a").isalnum():
        parser.error(f"--namespace {args.namespace}: letters, digits and _ only (a ROS name)")
    return World(args.name, args.zone, persons, script, namespace=args.namespace, blocks=blocks)


def _blocks(texts: list[str]) -> dict[str, str]:
    """``--block`` options in order: each block rests on the table or on one given before it, alone."""
    blocks: dict[str, str] = {}
    for text in texts:
        block, _, under = text.partition("=")
        if not block or block == TABLE or block in blocks:
            raise ValueError(f"--block {text}: each block once, named anything but '{TABLE}', like a=table")
        if under != TABLE and (under not in blocks or under in blocks.values()):
            raise ValueError(f"--block {text}: a block rests on '{TABLE}' or on a free block given before it")
        blocks[block] = under
    return blocks


def main() -> None:
    world = parse(sys.argv[1:])
    from skill_robot.servers import serve  # rclpy and the skill interfaces: after the arguments are good

    serve(world)


if __name__ == "__main__":
    main()
