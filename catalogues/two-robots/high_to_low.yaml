# highToLow catalogue of the two-robot session: what each robot does for each plan action. A command's
# robot: names the parameter of the robot that performs it (the NAO is ?s, the carrier ?k).
format: 1
domain: two-robots
default: none
actions:
  detect-child:
    parameters: [s, c]
    commands:
      - {command: look-around, args: [], robot: "{s}"}
      - {command: track-person, args: ["{c}"], robot: "{s}"}
  greet-child:
    parameters: [s, c]
    commands:
      - {command: say, args: ["Hello, {c}!"], robot: "{s}"}
      - {command: wave, args: [right-arm], robot: "{s}"}
  fetch-item:
    parameters: [s, c, i, st, k, home]
    commands:
      - {command: say, args: ["{c}, my friend is bringing the {i}."], robot: "{s}"}
      - {command: navigate, args: ["{st}"], robot: "{k}"}
      - {command: pick, args: ["{i}"], robot: "{k}"}
  bring-item:
    parameters: [k, i, st, s, c, pr]
    commands:
      - {command: navigate, args: ["{pr}"], robot: "{k}"}
      - {command: say, args: ["Here is the {i}."], robot: "{k}"}
  play-game:
    parameters: [i, pr, s, c]
    commands:
      - {command: say, args: ["Let's play with the {i}, {c}!"], robot: "{s}"}
      - {command: throw, args: ["{i}"], robot: "{s}"}
  call-child-back:
    parameters: [c, s]
    commands:
      - {command: say, args: ["{c}, come back please!"], robot: "{s}"}
      - {command: look-around, args: [], robot: "{s}"}
