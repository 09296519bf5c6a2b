# The C extension; the public API is typed in __init__.pyi.
from typing import Any

def __getattr__(name: str) -> Any: ...
