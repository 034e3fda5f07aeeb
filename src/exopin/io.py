"""File I/O: atomic writes, tables, safe XML parsing.

Every file exopin writes goes through :func:`atomic_write`: the bytes go to a
temporary file in the destination folder, are flushed and fsynced, and the
file is renamed over the destination. A reader never sees a partial file, and
an interrupted run leaves either the old file or none.
"""

from __future__ import annotations

import contextlib
import io as _io
import os
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import TYPE_CHECKING

from exopin.exceptions import OutputError, URDFError

if TYPE_CHECKING:
    import pandas as pd

TMP_PREFIX = ".exopin-tmp-"
STDOUT = "-"
"""The output path that means standard output (``-o -``)."""


def is_stdout(path) -> bool:
    """True if ``path`` is ``-`` (standard output)."""
    return path is not None and str(path) == STDOUT


def check_output_path(path: str | os.PathLike[str], *, param: str = "output") -> Path:
    """Check that ``path`` can be written as a file, without creating anything.

    Raises:
        OutputError: if it is a folder, its folder is missing, or not writable.
    """
    p = Path(path)
    if str(path) == "":
        raise OutputError(f"{param}: must be a file path, got an empty string")
    if is_stdout(path):
        return p
    if p.is_dir():
        raise OutputError(f"{param}: {str(p)!r} is a folder, expected a file path")
    parent = p.parent if str(p.parent) else Path(".")
    if not parent.is_dir():
        what = "is a file, not a folder" if parent.exists() else "does not exist"
        raise OutputError(f"{param}: folder {str(parent)!r} {what}")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise OutputError(f"{param}: folder {str(parent)!r} is not writable")
    return p


def check_output_dir(path: str | os.PathLike[str], *, param: str = "outdir",
                     create: bool = True) -> Path:
    """Check (and with ``create``, make) a folder that outputs are written into.

    Raises:
        OutputError: if it is a file, cannot be created or is not writable.
    """
    p = Path(path)
    if str(path) == "":
        raise OutputError(f"{param}: must be a folder path, got an empty string")
    if p.exists() and not p.is_dir():
        raise OutputError(f"{param}: {str(p)!r} is a file, expected a folder")
    if not p.exists():
        parent = p.parent if str(p.parent) else Path(".")
        if not parent.is_dir():
            what = "is a file, not a folder" if parent.exists() else "does not exist"
            raise OutputError(f"{param}: folder {str(parent)!r} {what}")
        if not os.access(parent, os.W_OK | os.X_OK):
            raise OutputError(f"{param}: folder {str(parent)!r} is not writable")
        if create:
            try:
                p.mkdir()
            except OSError as e:
                raise OutputError(f"{param}: cannot create {str(p)!r}: {e.strerror}") from None
        return p
    if not os.access(p, os.W_OK | os.X_OK):
        raise OutputError(f"{param}: folder {str(p)!r} is not writable")
    return p


@contextlib.contextmanager
def atomic_open(path: str | os.PathLike[str], mode: str = "wb") -> Iterator[_io.IOBase]:
    """Open a temporary file beside ``path``; on success fsync it and rename it to ``path``.

    On any exception the temporary file is removed and ``path`` is untouched.
    """
    p = check_output_path(path)
    fd, tmp = tempfile.mkstemp(prefix=TMP_PREFIX, suffix=p.suffix, dir=p.parent or ".")
    try:
        with os.fdopen(fd, mode, **({} if "b" in mode else {"encoding": "utf-8", "newline": ""})) as f:
            yield f
            f.flush()
            os.fsync(f.fileno())
        os.chmod(tmp, 0o644)
        os.replace(tmp, p)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise


def atomic_write(path: str | os.PathLike[str], data: bytes | str) -> Path:
    """Write ``data`` to ``path`` atomically (temp file, fsync, rename). Returns the path."""
    raw = data.encode("utf-8") if isinstance(data, str) else data
    if is_stdout(path):  # -o -: the bytes go to standard output
        import sys

        sys.stdout.flush()
        sys.stdout.buffer.write(raw)
        sys.stdout.buffer.flush()
        return Path(STDOUT)
    try:
        with atomic_open(path, "wb") as f:
            f.write(raw)
    except OutputError:
        raise
    except OSError as e:
        raise OutputError(f"output: cannot write {str(path)!r}: {e.strerror}") from None
    return Path(path)


def table_bytes(df: pd.DataFrame, fmt: str = "csv") -> bytes:
    """Serialise a table deterministically (CSV: shortest round-trip floats, LF line ends)."""
    if fmt == "csv":
        return df.to_csv(index=False, lineterminator="\n").encode("utf-8")
    if fmt == "parquet":
        buf = _io.BytesIO()
        df.to_parquet(buf, index=False)
        return buf.getvalue()
    raise OutputError(f"format: must be 'csv' or 'parquet', got {fmt!r}")


def write_table(df: pd.DataFrame, path: str | os.PathLike[str]) -> Path:
    """Write a DataFrame atomically; Parquet for ``.parquet``/``.pq``, CSV otherwise."""
    suffix = Path(path).suffix.lower()
    fmt = "parquet" if suffix in (".parquet", ".pq") else "csv"
    if fmt == "parquet":
        try:
            import pyarrow  # noqa: F401
        except ImportError:
            raise OutputError("output: Parquet needs pyarrow (pip install 'exopin[parquet]')") from None
    return atomic_write(path, table_bytes(df, fmt))


def remove_stale_temps(folder: str | os.PathLike[str]) -> int:
    """Remove temp files an interrupted run left in ``folder``; return how many."""
    n = 0
    for f in Path(folder).glob(TMP_PREFIX + "*"):
        with contextlib.suppress(OSError):
            f.unlink()
            n += 1
    return n


MAX_XML_BYTES = 20_000_000


def parse_xml(text: str | bytes, *, what: str = "URDF"):
    """Parse XML safely: no DTD at all, no entities, no external references, no network.

    A URDF never needs a ``<!DOCTYPE>``; refusing it outright also refuses
    entity expansion ("billion laughs"), external entities and external DTDs
    before the text reaches Pinocchio, yourdfpy or MuJoCo.

    Returns:
        The root ``xml.etree.ElementTree.Element``.

    Raises:
        URDFError: for malformed, oversized or unsafe XML (a DTD, entity
        declarations, external references).
    """
    import defusedxml.ElementTree as SafeET
    from defusedxml import DefusedXmlException

    if isinstance(text, str):
        raw = text.encode("utf-8")
    else:
        raw = text
    if len(raw) > MAX_XML_BYTES:
        raise URDFError(f"{what}: larger than {MAX_XML_BYTES} bytes")
    try:
        return SafeET.fromstring(raw, forbid_dtd=True, forbid_entities=True, forbid_external=True)
    except DefusedXmlException as e:
        raise URDFError(f"{what}: unsafe XML refused ({type(e).__name__}: a DTD, entities and external "
                        "references are not allowed)") from None
    except SafeET.ParseError as e:
        raise URDFError(f"{what}: not well-formed XML ({e})") from None
