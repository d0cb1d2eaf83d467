# The search preempted at 90 s and the same search re-sent 2 s later (executed by the
# benchmark driver).
name: preempt_resend
description: search preempted at 90 s, re-sent 2 s later
faults:
  - kind: preempt_search
    start: 90.0
    resend_after: 2.0
