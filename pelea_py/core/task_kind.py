"""unified-planning's problem-kind features said in PDDL's words: what a planner or the simulator lacks.

A planner that declines a task, or a task the sequential simulator cannot execute,
is explained to the user as ``durative actions`` or ``numeric fluents``, never as
``CONTINUOUS_TIME`` or ``INT_FLUENTS``.
"""

from __future__ import annotations

#: unified-planning's problem-kind features, in the words of PDDL: (words, features).
_FEATURE_WORDS = (
    ("durative actions", {"CONTINUOUS_TIME", "DISCRETE_TIME", "INTERMEDIATE_CONDITIONS_AND_EFFECTS",
                          "EXTERNAL_CONDITIONS_AND_EFFECTS", "TIMED_EFFECTS", "TIMED_GOALS", "DURATION_INEQUALITIES",
                          "SELF_OVERLAPPING", "INT_TYPE_DURATIONS", "REAL_TYPE_DURATIONS",
                          "STATIC_FLUENTS_IN_DURATIONS", "FLUENTS_IN_DURATIONS"}),
    ("processes and events", {"PROCESSES", "EVENTS"}),
    ("numeric fluents", {"INT_FLUENTS", "REAL_FLUENTS", "NUMERIC_FLUENTS", "INCREASE_EFFECTS", "DECREASE_EFFECTS",
                         "SIMPLE_NUMERIC_PLANNING", "GENERAL_NUMERIC_PLANNING", "FLUENTS_IN_NUMERIC_ASSIGNMENTS",
                         "STATIC_FLUENTS_IN_NUMERIC_ASSIGNMENTS"}),
    ("derived predicates", {"DERIVED_FLUENTS"}),
    ("conditional effects", {"CONDITIONAL_EFFECTS"}),
    ("forall effects", {"FORALL_EFFECTS"}),
    ("disjunctive conditions", {"DISJUNCTIVE_CONDITIONS"}),
    ("quantified conditions", {"EXISTENTIAL_CONDITIONS", "UNIVERSAL_CONDITIONS"}),
    ("negative conditions", {"NEGATIVE_CONDITIONS"}),
    ("equality", {"EQUALITIES"}),
    ("object fluents", {"OBJECT_FLUENTS", "FLUENTS_IN_OBJECT_ASSIGNMENTS", "STATIC_FLUENTS_IN_OBJECT_ASSIGNMENTS"}),
    ("action costs", {"ACTIONS_COST", "FLUENTS_IN_ACTIONS_COST", "STATIC_FLUENTS_IN_ACTIONS_COST",
                      "INT_NUMBERS_IN_ACTIONS_COST", "REAL_NUMBERS_IN_ACTIONS_COST"}),
)


def describe_features(features: set[str]) -> str:
    """``{"CONTINUOUS_TIME", "INT_TYPE_DURATIONS"}`` -> ``"durative actions"``; unknown ones in lower case."""
    words, left = [], set(features)
    for word, group in _FEATURE_WORDS:
        if left & group:
            words.append(word)
            left -= group
    words += sorted(f.lower().replace("_", " ") for f in left)
    return ", ".join(words)
