"""Deprecated alias module, issue 23: the plug-ins are compare/engines/plugins.py, the word
grammar boomdeploy/words.py."""
from ..words import (GROUP, check_word, entry_points, is_import_word, metadata,  # noqa: F401  deprecated alias, issue 23
                     parse_options)
from .engines.base import describe, engine_version  # noqa: F401  deprecated alias, issue 23
from .engines.plugins import (Adapter, adapter, as_engine, check_adapter, is_engine,  # noqa: F401  deprecated alias, issue 23
                              plugin)
