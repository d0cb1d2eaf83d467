"""Knowledge base (thesis 5.3, 5.5.3, 5.5.5): which objects are found in which room types,
and how related room types are. ROS-free.

Loader API (numpy arrays indexed by room-type id and object id, see
``active_object_search.core.vocab``):

- :func:`load_kb` -- KB (Eq. 5.1), 60 x 61;
- :func:`load_kb_star` -- KB* (Eq. 5.12), 60 x 61, for the shipped or a given N_v;
- :func:`load_relatedness` -- P(R_c | R_I) of Eq. 5.9, 60 x 60 (diagonal V_eq, rows sum
  to 1, symmetric);
- :func:`load_room_similarity` -- the room-type similarity behind it, 60 x 60;
- :func:`load_room_info` -- images per room type and the "estimated" flags.

The CLI is ``scripts/kb`` (``active_object_search.kb.cli``); docs/knowledge_base.md says
how the shipped files in ``data/kb/`` were made.
"""
from active_object_search.kb.store import (RoomInfo, load_kb, load_kb_star,  # noqa: F401
                                           load_relatedness, load_room_info,
                                           load_room_similarity, rebuild)
