"""Input and output: atomic writes and CSV tables with units in the header."""

from lvctl._lazy import lazy_exports

_EXPORTS = {
    "atomic_write": "atomic",
    "atomic_write_dir": "atomic",
    "atomic_outputs": "atomic",
    "OutputSet": "atomic",
    "Table": "table",
    "read_table": "table",
    "write_table": "table",
}
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)

__all__ = list(_EXPORTS)
