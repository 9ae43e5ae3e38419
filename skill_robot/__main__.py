"""``python -m skill_robot``: the skill robot's action servers and sensor topics, until Ctrl-C or SIGTERM.

Example: ``python -m skill_robot --name nao --zone entrance --person p1 --leave p1@play_motion#1``.
"""

from __future__ import annotations

import argparse
import sys

from skill_robot.world import Script, World, goal_ref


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
        script = Script(args.duration, dict(_pair(t) for t in args.skill_duration), {goal_ref(t) for t in args.fail},
                        {goal_ref(t) for t in args.hang}, leave, args.return_after)
    except ValueError as error:
        parser.error(str(error))
    persons = {}
    for text in args.person:
        person, _, zone = text.partition("=")
        persons[person] = zone or args.zone
    if args.namespace and not args.namespace.replace("_", "a").isalnum():
        parser.error(f"--namespace {args.namespace}: letters, digits and _ only (a ROS name)")
    return World(args.name, args.zone, persons, script, namespace=args.namespace)


def main() -> None:
    world = parse(sys.argv[1:])
    from skill_robot.servers import serve  # rclpy and the skill interfaces: after the arguments are good

    serve(world)


if __name__ == "__main__":
    main()
