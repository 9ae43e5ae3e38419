# A reading with the wrong number of arguments.
# The person tracker reports who it sees and who stands in which zone.
format: 1
domain: rehabilitation
default: identity
predicates:
  detected-patient: {reading: person-tracker/detected}
  at-training-area: {reading: person-tracker/in-zone}
  patient-left: {reading: person-tracker/left-zone, arity: 2}
