"""The use-case compiler: a domain expert's workflow model (XML) to PDDL 2.1.

The model is read and validated by :mod:`compiler.reader`, checked by
:mod:`compiler.checks`, formalized as the paper describes by
:mod:`compiler.formalize` (numeric target) and :mod:`compiler.classical`,
and written by :mod:`compiler.output`.
"""

from compiler.errors import ModelError, ModelWarning
from compiler.pipeline import CompiledUseCase, compile_file

__all__ = ["ModelError", "ModelWarning", "CompiledUseCase", "compile_file"]
