# A restorer's words given a parameter: a restorer takes none.
# Arguments are the action's parameters in braces. Actions not listed are sent as they are.
format: 1
domain: rehabilitation
default: identity
actions:
  restore-island-1:
    parameters: [r]
    commands:
      - {command: say, args: ["Let's start again."]}
  detect-patient:
    parameters: [r, p]
    commands:
      - {command: look-around, args: []}
      - {command: track-person, args: ["{p}"]}
  identify-patient:
    parameters: [r, p]
    commands:
      - {command: recognise-face, args: ["{p}"]}
  greet-patient:
    parameters: [r, p]
    commands:
      - {command: say, args: ["Hello, {p}!"]}
      - {command: wave, args: [right-arm]}
  go-to-training-area:
    parameters: [r, p, tr]
    commands:
      - {command: say, args: ["{p}, come with me to the {tr}."]}
      - {command: navigate, args: ["{tr}"]}
  start-training:
    parameters: [r, p, tr, s]
    commands:
      - {command: say, args: ["Let's start session {s}."]}
  execute-pose:
    parameters: [r, p, s, e]
    commands:
      - {command: perform-pose, args: ["{e}"]}
      - {command: say, args: ["Now you, {p}."]}
  correct-pose:
    parameters: [r, e, p]
    commands:
      - {command: check-pose, args: ["{p}", "{e}"]}
  finish-pose:
    parameters: [r, e, p]
    commands:
      - {command: say, args: ["Well done!"]}
  finish-exercise:
    parameters: [r, p, s, e]
    commands:
      - {command: say, args: ["Exercise {e} finished, great work {p}!"]}
  search-patient:
    parameters: [p, r, tr]
    commands:
      - {command: say, args: ["{p}, where are you?"]}
      - {command: look-around, args: []}
      - {command: say, args: ["Please come back to the {tr}."]}
