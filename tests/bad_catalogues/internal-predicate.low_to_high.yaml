# A reading for a fact the robot keeps itself, not a sensed one.
# The person tracker reports who it sees and who stands in which zone.
format: 1
domain: rehabilitation
default: identity
predicates:
  greeted-patient: {reading: face/smiled}
  detected-patient: {reading: person-tracker/detected}
  at-training-area: {reading: person-tracker/in-zone}
  patient-left: {reading: person-tracker/left-zone}
