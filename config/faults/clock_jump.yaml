# A bag looped: at 60 s the clock (and every relayed stamp) goes back 30 s and runs on.
name: clock_jump
description: /clock jumps back 30 s at 60 s
faults:
  - kind: clock_jump
    start: 60.0
    back: 30.0
