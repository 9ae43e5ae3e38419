# Robot catalogue of the skill robot (python -m skill_robot) playing the blocks game: each move is a
# manipulate goal, by the robot itself (agent nao) or by the child, whom the robot asks and watches;
# the table's perception says where each block rests and what is free.
# Use it with: pelea run blocks-game --robot catalogues/blocks-game/skill_robot.yaml
# (the skill robot started with: --name nao --person child --block a=table --block c=a --block b=table)
format: 1
robot: skill-robot
commands:
  # The plan's actions go to the robot as they are (no highToLow catalogue: identity), with their parameters.
  pick-up:
    args: [block, player]
    action: /skill/manipulate
    type: pelea_skills/action/Manipulate
    goal: {agent: "{player}", verb: pick, object: "{block}"}
    succeeded: {field: error_code, equals: 0}
    reason: error_msg
  unstack:
    args: [block, under, player]
    action: /skill/manipulate
    type: pelea_skills/action/Manipulate
    goal: {agent: "{player}", verb: pick, object: "{block}"}
    succeeded: {field: error_code, equals: 0}
    reason: error_msg
  put-down:
    args: [block, player]
    action: /skill/manipulate
    type: pelea_skills/action/Manipulate
    goal: {agent: "{player}", verb: place, object: "{block}", target: table}
    succeeded: {field: error_code, equals: 0}
    reason: error_msg
  stack:
    args: [block, player, under]  # in the order of the action's parameters: (stack ?b ?pl ?u)
    action: /skill/manipulate
    type: pelea_skills/action/Manipulate
    goal: {agent: "{player}", verb: place, object: "{block}", target: "{under}"}
    succeeded: {field: error_code, equals: 0}
    reason: error_msg
  start-game:
    action: /skill/say
    type: pelea_skills/action/Say
    goal: {text: "Let's build a tower together!"}
    reason: error_msg
  change-player:
    args: [player, other]
    action: /skill/say
    type: pelea_skills/action/Say
    goal: {text: "Your turn, {other}."}
    reason: error_msg
  finish-exercise:
    action: /skill/say
    type: pelea_skills/action/Say
    goal: {text: "Well done, the tower is built!"}
    reason: error_msg
sensors:
  # One message holds the whole table, so the facts it gives change together.
  - {topic: /scene/table, type: pelea_skills/msg/TableScene, each: on_table, reading: on-table, args: ["{item}"]}
  - {topic: /scene/table, type: pelea_skills/msg/TableScene, each: stacked, reading: "on",
     args: ["{item.id}", "{item.zone}"]}
  - {topic: /scene/table, type: pelea_skills/msg/TableScene, each: held, reading: holding-by,
     args: ["{item.id}", "{item.zone}"]}
  - {topic: /scene/table, type: pelea_skills/msg/TableScene, each: clear, reading: clear, args: ["{item}"]}
  - {topic: /scene/table, type: pelea_skills/msg/TableScene, each: free_hands, reading: arm-empty, args: ["{item}"]}
