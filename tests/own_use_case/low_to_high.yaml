# Which sensor reading means which fact, for the memory game.
format: 1
domain: memory-game
default: identity
predicates:
  resident-present: {reading: people/seated-at-table}
  resident-tired: {reading: face/yawning}
