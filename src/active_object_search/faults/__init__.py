"""Fault injection for the simulated search (issue 17; docs/reliability.md): the
scenario schema and its validation (:mod:`.scenario`), the message faults as pure
functions (:mod:`.mangle`) and the scenario as a state machine over the relayed
messages (:mod:`.injector`). ROS-free; the node is ``nodes/fault_injector.py``."""
from active_object_search.faults.scenario import (FAULT_KINDS, TOPICS, Fault,  # noqa: F401
                                                  FaultScenarioError, Scenario,
                                                  load_scenario, scenario_from_dict)
