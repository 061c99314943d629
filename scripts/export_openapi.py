"""Write the service's OpenAPI document to `openapi.yaml` at the repository root.

    python scripts/export_openapi.py            # (re)generate openapi.yaml
    python scripts/export_openapi.py --check    # exit 1, with a diff, when openapi.yaml is out of date

The document is built from `create_app(Settings(...))` with the settings' defaults only (no `.env`, no
environment variables), so the output depends on the code alone. Keys keep FastAPI's order.
"""

from __future__ import annotations

import argparse
import difflib
import sys
from pathlib import Path
from typing import Any

import yaml

ROOT = Path(__file__).resolve().parent.parent
DEFAULT_OUTPUT = ROOT / "openapi.yaml"


# PyYAML ships no type stubs (types-PyYAML is not a dependency), so mypy sees SafeDumper as Any.
class _Dumper(yaml.SafeDumper):  # type: ignore[misc]
    """Block style, no aliases (the same object twice is written out twice)."""

    def ignore_aliases(self, data: Any) -> bool:
        return True


def default_settings() -> Any:
    """The settings' defaults, ignoring `.env` and the process environment."""
    from runtime.settings import Settings

    class _Defaults(Settings):
        @classmethod
        def settings_customise_sources(cls, settings_cls: Any, init_settings: Any, *args: Any, **kwargs: Any) -> Any:
            return (init_settings,)

    return _Defaults()


def build_document() -> dict[str, Any]:
    from service.app import create_app

    document: dict[str, Any] = create_app(default_settings()).openapi()
    return document


def render(document: dict[str, Any]) -> str:
    text: str = yaml.dump(
        document, Dumper=_Dumper, sort_keys=False, allow_unicode=True, default_flow_style=False, width=100_000
    )
    return text


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="compare with the committed file instead of writing")
    parser.add_argument("--output", type=Path, default=DEFAULT_OUTPUT, help="default: openapi.yaml at the repo root")
    args = parser.parse_args(argv)
    text = render(build_document())
    if args.check:
        try:
            committed = args.output.read_text()
        except FileNotFoundError:
            print(f"{args.output} does not exist; run `python scripts/export_openapi.py`", file=sys.stderr)
            return 1
        if committed == text:
            print(f"{args.output} is up to date")
            return 0
        diff = difflib.unified_diff(
            committed.splitlines(keepends=True), text.splitlines(keepends=True),
            fromfile=f"{args.output} (committed)", tofile=f"{args.output} (from the app)",
        )
        sys.stdout.writelines(diff)
        print(f"\n{args.output} is out of date; run `python scripts/export_openapi.py`", file=sys.stderr)
        return 1
    args.output.write_text(text)
    print(f"wrote {args.output}")
    return 0


if __name__ == "__main__":
    sys.path.insert(0, str(ROOT))
    raise SystemExit(main())
