# Robot catalogue of two skill robots (python -m skill_robot --namespace nao / --namespace tiago): each
# robot's servers and topics are under its own name, and each command goes to the robot highToLow names.
# pelea run two-robots --robot catalogues/two-robots/skill_robots.yaml
format: 1
robot: two skill robots
robots: [nao, tiago]
commands:
  say:
    args: [text]
    action: /{robot}/skill/say
    type: pelea_skills/action/Say
    goal: {text: "{text}"}
    reason: error_msg
  wave:
    args: [arm]
    action: /{robot}/skill/play_motion
    type: pelea_skills/action/PlayMotion
    goal: {motion: wave, args: ["{arm}"]}
    reason: error_msg
  throw:
    args: [item]
    action: /{robot}/skill/play_motion
    type: pelea_skills/action/PlayMotion
    goal: {motion: throw, args: ["{item}"]}
    reason: error_msg
  pick:
    args: [item]
    action: /{robot}/skill/play_motion
    type: pelea_skills/action/PlayMotion
    goal: {motion: pick, args: ["{item}"]}
    reason: error_msg
  navigate:
    args: [place]
    action: /{robot}/skill/navigate_to
    type: pelea_skills/action/NavigateTo
    goal: {target: "{place}"}
    reason: error_msg
  look-around:
    action: /{robot}/skill/look_for_human
    type: pelea_skills/action/LookForHuman
    goal: {person_id: ""}
    reason: error_msg
  track-person:
    args: [person]
    action: /{robot}/skill/look_for_human
    type: pelea_skills/action/LookForHuman
    goal: {person_id: "{person}"}
    reason: error_msg
sensors:
  - topic: /{robot}/humans/persons/tracked
    type: pelea_skills/msg/IdsList
    each: ids
    reading: person-tracker/detected
    args: ["{robot}", "{item}"]
  - topic: /{robot}/humans/persons/tracked
    type: pelea_skills/msg/IdsList
    gone: ids
    reading: person-tracker/left-zone
    args: ["{item}"]
  - topic: /{robot}/humans/placements
    type: pelea_skills/msg/Placements
    each: placements
    reading: person-tracker/in-zone
    args: ["{item.id}", "{item.zone}"]
