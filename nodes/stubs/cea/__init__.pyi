# The `cea` wheel's own stubs (cea/lib/libcea.pyi) do not parse under mypy (parameters
# without defaults after defaulted ones); the type check uses this opaque stub instead.
from typing import Any

def __getattr__(name: str) -> Any: ...
