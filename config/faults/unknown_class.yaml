# A search for a class the vocabulary does not know sent at 10 s (executed by the
# benchmark driver); it must be rejected with a result text that lists the classes.
name: unknown_class
description: search for an unknown class
faults:
  - kind: unknown_class
    start: 10.0
    object_class: spork
