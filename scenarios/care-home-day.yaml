# A day at a care home: three rooms, one robot each, all served at once by `pelea serve`.
# Each session runs in the namespace named by its name (/room1, ...), on one ROS domain.
sessions:
  - name: room1
    model: rehabilitation                            # a shipped scenario, or a model .xml beside this file
    inject_after: [[correct-pose, patient-left p1]]  # the child walks away during the first correction
  - name: room2
    model: rehabilitation
    inject_after: [[greet-patient, patient-left p1]] # ... or right after the greeting
  - name: room3
    model: free-play
    inject_after: [[lead-activity ana nao dance, child-upset ana]]
