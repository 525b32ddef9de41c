"""Reading a case XML file safely, validating it against the shipped XSD, and turning it into a
:class:`~gencase.config.CaseConfig` with the origin (file:line: <element>) of every value.

Case files travel between people, so parsing is defensive: the file size is capped before parsing,
the text must be UTF-8, DOCTYPE and entity declarations are rejected, and lxml runs with entity
resolution, DTD loading and network access off and huge_tree off (libxml2's own size limits stay on).
"""
from __future__ import annotations

import dataclasses
import re
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any

from lxml import etree

from gencase import config as C
from gencase.errors import CaseError, Origin
from gencase.fields import field_hints, parse_value

MAX_CASE_BYTES = 1 << 20  # 1 MiB: a case file is a few kilobytes
MAX_ATTR_CHARS = 1000  # longest attribute value accepted (lists of output fields are the longest)
CASE_VERSION = 1

#: XML attributes that are not dataclass fields, and dataclass fields that are not XML attributes.
_NOT_XML = {("damping", "enabled"), ("current", "table_z"), ("current", "table_u")}


@dataclass
class ParsedCase:
    """A case as read: the configuration, where each value came from, and the source text."""

    config: C.CaseConfig
    path: Path
    source: bytes
    origins: dict[str, Origin] = field(default_factory=dict)  # "section.field" or "section" -> Origin
    overrides: list[str] = field(default_factory=list)  # the --set options applied, in order

    def origin(self, key: str) -> Origin:
        """Where ``key`` ("section.field") was given, else its section element, else the root."""
        if key in self.origins:
            return self.origins[key]
        section = key.split(".", 1)[0]
        return self.origins.get(section, self.origins.get("case", Origin(str(self.path))))


def render_element(elem: etree._Element, attr: str | None = None) -> str:
    """``<tag attr="value">`` (value shortened) or ``<tag>``: how an element is named in messages."""
    tag = elem.tag if isinstance(elem.tag, str) else "?"
    if attr is None or attr not in elem.attrib:
        return f"<{tag}>"
    value = elem.attrib[attr]
    if len(value) > 40:
        value = value[:37] + "..."
    return f'<{tag} {attr}="{value}">'


def _line_of(data: bytes, index: int) -> int:
    return data.count(b"\n", 0, index) + 1


def read_case_bytes(path: Path) -> bytes:
    """Read a case file, refusing anything larger than MAX_CASE_BYTES before reading it all."""
    name = str(path)
    if not path.exists():
        raise CaseError("no such file", Origin(name))
    if not path.is_file():
        raise CaseError("not a regular file", Origin(name))
    size = path.stat().st_size
    if size > MAX_CASE_BYTES:
        raise CaseError(f"file is {size} bytes; a case file may be at most {MAX_CASE_BYTES}", Origin(name))
    with path.open("rb") as f:
        data = f.read(MAX_CASE_BYTES + 1)
    if len(data) > MAX_CASE_BYTES:
        raise CaseError(f"file exceeds {MAX_CASE_BYTES} bytes", Origin(name))
    return data


def parse_xml(data: bytes, name: str) -> etree._Element:
    """Parse ``data`` safely and return the root element; reject DTDs, entities and non-UTF-8 text."""
    try:
        data.decode("utf-8")
    except UnicodeDecodeError as e:
        raise CaseError("the file is not UTF-8 text", Origin(f"{name}:{_line_of(data, e.start)}")) from None
    for token in (b"<!DOCTYPE", b"<!ENTITY"):
        i = data.find(token)
        if i >= 0:
            raise CaseError(
                f"{token.decode()} is not allowed in a case file (no DTDs or entities)",
                Origin(f"{name}:{_line_of(data, i)}"),
            )
    parser = etree.XMLParser(
        resolve_entities=False,
        no_network=True,
        load_dtd=False,
        dtd_validation=False,
        huge_tree=False,
        remove_pis=True,
        collect_ids=False,
    )
    try:
        root = etree.fromstring(data, parser)
    except etree.XMLSyntaxError as e:
        line = e.lineno if e.lineno else 1
        raise CaseError(f"malformed XML: {e.msg}", Origin(f"{name}:{line}")) from None
    tree = root.getroottree()
    if tree.docinfo.internalDTD is not None or tree.docinfo.doctype:
        raise CaseError("a DOCTYPE is not allowed in a case file", Origin(f"{name}:1"))
    for node in root.iter():
        if isinstance(node, etree._Entity):
            raise CaseError("entity references are not allowed", Origin(f"{name}:{node.sourceline}"))
        if isinstance(node.tag, str):
            for attr, value in node.attrib.items():
                if len(value) > MAX_ATTR_CHARS:
                    raise CaseError(
                        f"attribute {attr} is {len(value)} characters long; at most {MAX_ATTR_CHARS}",
                        Origin(f"{name}:{node.sourceline}", render_element(node)),
                    )
    return root


_schema: etree.XMLSchema | None = None


def schema() -> etree.XMLSchema:
    """The case schema shipped in the package (gencase/schema/case.xsd), loaded once."""
    global _schema
    if _schema is None:
        text = resources.files("gencase").joinpath("schema/case.xsd").read_bytes()
        parser = etree.XMLParser(resolve_entities=False, no_network=True, load_dtd=False)
        _schema = etree.XMLSchema(etree.fromstring(text, parser))
    return _schema


_SCHEMA_MSG = re.compile(r"^Element '([^']+)'(?:, attribute '([^']+)')?: (.*)$", re.S)


def validate_schema(root: etree._Element, name: str) -> None:
    """Validate against the XSD; raise CaseError listing the errors (at most 5) with line and element."""
    xsd = schema()
    if xsd.validate(root):
        return
    lines: list[str] = []
    first: Origin | None = None
    first_detail = ""
    tree = root.getroottree()
    for entry in list(xsd.error_log)[:5]:
        elem = None
        if entry.path:
            try:
                found = tree.xpath(entry.path)
                elem = found[0] if found else None
            except etree.XPathError:
                elem = None
        m = _SCHEMA_MSG.match(entry.message)
        attr = m.group(2) if m else None
        detail = m.group(3) if m else entry.message
        rendered = render_element(elem, attr) if elem is not None else ""
        origin = Origin(f"{name}:{entry.line}", rendered)
        lines.append(f"{origin.prefix()}: {detail}")
        if first is None:
            first, first_detail = origin, detail
    assert first is not None
    more = "" if len(lines) == 1 else "\n" + "\n".join(lines[1:])
    raise CaseError(first_detail + more, first)


def _section_values(
    elem: etree._Element, section: str, cls: type, name: str, origins: dict[str, Origin]
) -> dict[str, Any]:
    """Parse the attributes of a section element into typed dataclass field values."""
    hints = field_hints(cls)
    values: dict[str, Any] = {}
    for attr, text in elem.attrib.items():
        origin = Origin(f"{name}:{elem.sourceline}", render_element(elem, attr))
        if attr not in hints or (section, attr) in _NOT_XML:  # the schema already rejects these
            raise CaseError(f"unknown attribute {attr}", origin)
        try:
            values[attr] = parse_value(text, hints[attr])
        except ValueError as e:
            raise CaseError(f"{attr}: {e}", origin) from None
        origins[f"{section}.{attr}"] = origin
    return values


def case_from_root(root: etree._Element, name: str) -> tuple[C.CaseConfig, dict[str, Origin]]:
    """Build the configuration from a schema-valid root element."""
    origins: dict[str, Origin] = {"case": Origin(f"{name}:{root.sourceline}", render_element(root))}
    version = int(root.get("version", "0"))
    if version != CASE_VERSION:
        raise CaseError(
            f"version {version} is not supported (expected {CASE_VERSION})",
            Origin(f"{name}:{root.sourceline}", render_element(root, "version")),
        )
    kwargs: dict[str, Any] = {"name": root.get("name", "")}
    cfg = C.CaseConfig(**kwargs)
    sections: dict[str, Any] = {}
    for elem in root:
        if not isinstance(elem.tag, str):
            continue  # comments
        tag = elem.tag
        origins[tag] = Origin(f"{name}:{elem.sourceline}", render_element(elem))
        if tag == "description":
            sections["description"] = (elem.text or "").strip()
        elif tag == "gauges":
            gauges = [g for g in elem if isinstance(g.tag, str)]  # skip comments
            sections["gauges"] = tuple(_gauge(g, name, i, origins) for i, g in enumerate(gauges))
        elif tag in C.SECTIONS:
            current = getattr(cfg, tag)
            table_file = elem.attrib.pop("file", None) if tag == "current" else None
            values = _section_values(elem, tag, type(current), name, origins)
            if tag == "damping":
                values["enabled"] = True
            if tag == "current":
                points = [p for p in elem if isinstance(p.tag, str)]
                if points:
                    values["table_z"] = tuple(_point_value(p, "z", name) for p in points)
                    values["table_u"] = tuple(_point_value(p, "u", name) for p in points)
                    origins["current.table_z"] = origins["current.table_u"] = Origin(
                        f"{name}:{points[0].sourceline}", render_element(points[0])
                    )
                if table_file is not None:
                    elem.set("file", table_file)
                    origin = Origin(f"{name}:{elem.sourceline}", render_element(elem, "file"))
                    if points:
                        raise CaseError("give the table as <point> elements or as a file, not both", origin)
                    values["table_z"], values["table_u"] = _table_file(table_file, name, origin)
                    origins["current.table_z"] = origins["current.table_u"] = origin
            sections[tag] = dataclasses.replace(current, **values)
        else:  # unreachable after schema validation
            raise CaseError("unknown element", origins[tag])
    return dataclasses.replace(cfg, **sections), origins


def _point_value(elem: etree._Element, attr: str, name: str) -> float:
    """A finite number of a <point z= u=/> (xs:double also admits INF and NaN)."""
    try:
        return float(parse_value(elem.get(attr, ""), float))
    except ValueError as e:
        raise CaseError(f"{attr}: {e}", Origin(f"{name}:{elem.sourceline}", render_element(elem, attr))) from None


MAX_TABLE_BYTES = 1 << 20  # a current profile is a few kilobytes


def _table_file(rel: str, case_name: str, origin: Origin) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """Read a tabulated current profile (CSV ``z,U``, theory frame) named by <current file="...">.
    The path is relative to the case file and must stay inside its folder (a case file that travels
    must not reach elsewhere on the reader's disk); monotonicity and range are checked on resolve."""
    from gencase.theory.currents import CurrentProfileError, read_current_csv

    rel_path = Path(rel)
    if rel_path.is_absolute() or ".." in rel_path.parts or not rel:
        raise CaseError(f"file {rel!r}: expected a path relative to the case file, inside its folder", origin)
    path = Path(case_name).resolve().parent / rel_path
    if not path.is_file():
        raise CaseError(f"file {rel!r}: no such file ({path})", origin)
    if path.stat().st_size > MAX_TABLE_BYTES:
        raise CaseError(f"file {rel!r}: larger than {MAX_TABLE_BYTES} bytes", origin)
    try:
        return read_current_csv(path)  # checked against the depth on resolve
    except (CurrentProfileError, ValueError) as e:
        raise CaseError(f"file {rel!r}: {e}", origin) from None


def _gauge(elem: etree._Element, name: str, index: int, origins: dict[str, Origin]) -> C.GaugeConfig:
    hints = field_hints(C.GaugeConfig)
    values: dict[str, Any] = {}
    for attr, text in elem.attrib.items():
        origin = Origin(f"{name}:{elem.sourceline}", render_element(elem, attr))
        try:
            values[attr] = parse_value(text, hints[attr])
        except (ValueError, KeyError) as e:
            raise CaseError(f"{attr}: {e}", origin) from None
    origins[f"gauges.{index}"] = Origin(f"{name}:{elem.sourceline}", render_element(elem, "name"))
    return C.GaugeConfig(**values)


def load_case(path: str | Path) -> ParsedCase:
    """Read, parse and schema-validate a case file; the range checks come later (gencase.resolve)."""
    p = Path(path)
    name = str(p)
    data = read_case_bytes(p)
    root = parse_xml(data, name)
    validate_schema(root, name)
    cfg, origins = case_from_root(root, name)
    return ParsedCase(config=cfg, path=p, source=data, origins=origins)
