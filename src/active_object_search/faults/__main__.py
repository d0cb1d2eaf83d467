"""``python -m active_object_search.faults FILE...``: validate fault scenario files and
print their faults (exit status 1 when one does not validate; docs/reliability.md)."""
from active_object_search.faults.scenario import main

raise SystemExit(main())
