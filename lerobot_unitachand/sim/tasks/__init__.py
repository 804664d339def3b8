"""Task environments of the paper's experiments (gymnasium), registered for ``lerobot-eval``.

Env types (LeRobot ``EnvConfig`` names): ``unitachand_softhard``, ``unitachand_locating``,
``unitachand_compliant``, ``unitachand_classification``, ``unitachand_oneshot``; each takes
``--env.domain=human|robot``.

==============================  ==========================  ===================  ======  ===================
env type (gym id ``lerobot_     state ``agent_pos``          action               steps   judged
policy_unitachand/<Name>-v0``)                                                    (20 Hz)
==============================  ==========================  ===================  ======  ===================
``unitachand_softhard``         EEF x, y, z (m)             EEF x, y, z target   160     on release
``unitachand_locating``         EEF x, y                    EEF x, y target      64      at the end
``unitachand_compliant``        EEF x, y                    EEF Δx, Δy (≤ 1 cm)  20      at the end
``unitachand_classification``   EEF x, y, z                 10 class scores      10      at the end
``unitachand_oneshot``          6 RM65 joints (rad)         6 joint targets      200     on release
==============================  ==========================  ===================  ======  ===================

Every observation also carries the domain's tactile readings and pose (``glove.raw`` + ``glove.pose`` or
``inspire.raw`` + ``inspire.joints``) and ``domain``; the one-shot task adds the camera image
``pixels/front``. Keys, spaces and LeRobot features: :mod:`.spec`; every parameter: :mod:`.settings`;
the shared episode machinery: :mod:`.base` (and :mod:`.pickplace` for the two pick-and-place tasks);
each task's physics, expert and success criterion: its own module. Demonstrations: :mod:`.demos`
(``unitachand demos``).
"""
