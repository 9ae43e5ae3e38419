# A predicate without its reading.
# The person tracker reports who it sees and who stands in which zone.
format: 1
domain: rehabilitation
default: identity
predicates:
  detected-patient: {sensor: person-tracker/detected}
  at-training-area: {reading: person-tracker/in-zone}
  patient-left: {reading: person-tracker/left-zone}
