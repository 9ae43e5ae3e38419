# What the robot does for each action of the memory game (written by the care team).
format: 1
domain: memory-game
default: identity
actions:
  notice-resident:
    parameters: [r, res]
    commands:
      - {command: look-around, args: []}
  welcome-resident:
    parameters: [r, res]
    commands:
      - {command: say, args: ["Good morning, {res}! I am {r}."]}
  start-game:
    parameters: [r, res]
    commands:
      - {command: say, args: ["Shall we play the card game, {res}?"]}
  show-cards:
    parameters: [r, res]
    commands:
      - {command: show-tablet, args: [cards]}
      - {command: say, args: ["Which card did you see before, {res}?"]}
  praise-answer:
    parameters: [r, res]
    commands:
      - {command: say, args: ["Well remembered, {res}!"]}
  end-game:
    parameters: [r, res]
    commands:
      - {command: say, args: ["That was the last round. Thank you, {res}."]}
  offer-break:
    parameters: [res, r]
    commands:
      - {command: say, args: ["Let's rest a moment, {res}."]}
