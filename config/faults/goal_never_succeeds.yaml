# move_base goals sent between 60 and 90 s never succeed (executed by the benchmark
# driver).
name: goal_never_succeeds
description: move_base goals never succeed for 30 s
faults:
  - kind: goal_never_succeeds
    start: 60.0
    duration: 30.0
