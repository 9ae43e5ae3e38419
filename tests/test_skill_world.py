"""The skill robot's table without ROS: a move is done only where the blocks allow it, as a real robot's would be."""

from __future__ import annotations

import pytest

from skill_robot.__main__ import parse
from skill_robot.world import World


def _table() -> World:
    return parse(["--name", "nao", "--person", "child", "--block", "a=table", "--block", "c=a", "--block", "b=table"])


def test_the_scene_says_what_rests_where_and_what_is_free():
    scene = _table().scene()
    assert scene == {"on_table": ["a", "b"], "stacked": [("c", "a")], "held": [], "clear": ["b", "c"],
                     "free_hands": ["nao", "child"]}


@pytest.mark.parametrize(("moves", "why"), [
    ([("child", "pick", "a", "")], "a is not free to pick up"),  # c is on it
    ([("child", "pick", "c", ""), ("child", "pick", "b", "")], "child already holds c"),
    ([("nao", "place", "b", "table")], "nao does not hold b"),
    ([("nao", "pick", "b", ""), ("nao", "place", "b", "b")], "b cannot go on b"),
    ([("nao", "pick", "b", ""), ("nao", "place", "b", "a")], "b cannot go on a"),  # c is on a
    ([("ann", "pick", "b", "")], "ann is not at the table"),
    ([("nao", "pick", "z", "")], "there is no block 'z' on the table"),
])
def test_a_move_the_table_does_not_allow_fails_with_its_reason(moves, why):
    world = _table()
    *before, last = moves
    for move in before:
        assert world.manipulate(*move) == (True, "")
    assert world.manipulate(*last) == (False, why)


def test_a_block_knocked_over_brings_down_what_is_on_it_and_out_of_a_hand():
    world = _table()
    assert world.manipulate("nao", "pick", "b", "") == (True, "")
    assert world.manipulate("nao", "place", "b", "c") == (True, "")
    assert world.knock_over("a") == ["a", "c", "b"]
    assert world.scene()["on_table"] == ["a", "b", "c"]
    world.manipulate("child", "pick", "a", "")
    world.knock_over("a")
    assert world.scene()["free_hands"] == ["nao", "child"]


@pytest.mark.parametrize(("options", "said"), [
    (["--block", "a=b"], "a block rests on 'table' or on a free block given before it"),
    (["--block", "a=table", "--block", "b=a", "--block", "c=a"], "a free block given before it"),
    (["--block", "table=table"], "named anything but 'table'"),
    (["--block", "a=table", "--topple", "z@manipulate#1"], "with a block given by --block"),
])
def test_a_table_that_cannot_be_is_refused_with_the_option(options, said, capsys):
    with pytest.raises(SystemExit):
        parse(options)
    assert said in capsys.readouterr().err
