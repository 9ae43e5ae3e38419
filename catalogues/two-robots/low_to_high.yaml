# lowToHigh catalogue of the two-robot session: each robot's person tracker and where the robots are.
format: 1
domain: two-robots
default: identity
predicates:
  detected: {reading: person-tracker/detected}
  robot-at: {reading: person-tracker/in-zone}
  child-left: {reading: person-tracker/left-zone}
