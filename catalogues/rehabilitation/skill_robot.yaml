# Robot catalogue of the skill robot (python -m skill_robot): how it performs each command that the
# rehabilitation's highToLow catalogue sends, and which readings its person tracker gives.
# Use it with: pelea run rehabilitation --robot catalogues/rehabilitation/skill_robot.yaml
format: 1
robot: skill-robot
commands:
  say:
    args: [text]
    action: /skill/say
    type: pelea_skills/action/Say
    goal: {text: "{text}"}
    succeeded: {field: error_code, equals: 0}
    reason: error_msg
  navigate:
    args: [place]
    action: /skill/navigate_to
    type: pelea_skills/action/NavigateTo
    goal: {target: "{place}"}
    reason: error_msg
  look-around:
    action: /skill/look_for_human
    type: pelea_skills/action/LookForHuman
    goal: {person_id: ""}
    reason: error_msg
  track-person:
    args: [person]
    action: /skill/look_for_human
    type: pelea_skills/action/LookForHuman
    goal: {person_id: "{person}"}
    reason: error_msg
  recognise-face:
    args: [person]
    action: /skill/look_at
    type: pelea_skills/action/LookAt
    goal: {target: "{person}"}
    reason: error_msg
  wave:
    args: [arm]
    action: /skill/play_motion
    type: pelea_skills/action/PlayMotion
    goal: {motion: wave, args: ["{arm}"]}
    reason: error_msg
  perform-pose:
    args: [pose]
    action: /skill/play_motion
    type: pelea_skills/action/PlayMotion
    goal: {motion: "{pose}", speed: 0.8}
    reason: error_msg
  check-pose:
    args: [person, pose]
    action: /skill/look_at
    type: pelea_skills/action/LookAt
    goal: {target: "{person}"}
    reason: error_msg
sensors:
  # Each tracked person is detected by the robot (the robot's id is the problem's robot object).
  - topic: /humans/persons/tracked
    type: pelea_skills/msg/IdsList
    each: ids
    reading: person-tracker/detected
    args: [nao, "{item}"]
  # A person once tracked and no longer listed has left.
  - topic: /humans/persons/tracked
    type: pelea_skills/msg/IdsList
    gone: ids
    reading: person-tracker/left-zone
    args: ["{item}"]
  # Who is in which zone (the robot too).
  - topic: /humans/placements
    type: pelea_skills/msg/Placements
    each: placements
    reading: person-tracker/in-zone
    args: ["{item.id}", "{item.zone}"]
