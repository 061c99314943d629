"""The browser viewer: static files under `/ui` (vanilla JavaScript, nothing fetched from elsewhere,
no build step), and `/` sending people there. Neither is part of the API's contract."""

from __future__ import annotations

from pathlib import Path

from fastapi import APIRouter, FastAPI, Request
from fastapi.responses import RedirectResponse
from fastapi.staticfiles import StaticFiles

__all__ = ["mount", "router"]

VIEWER = Path(__file__).resolve().parents[1] / "viewer"

router = APIRouter(include_in_schema=False)


@router.api_route("/", methods=["GET", "HEAD"])
def home(request: Request) -> RedirectResponse:
    query = request.url.query  # /?env=difficult3 opens the viewer on that environment
    return RedirectResponse("/ui/" + (f"?{query}" if query else ""), status_code=307)


def mount(app: FastAPI) -> None:
    """Serve the viewer's files at /ui/ (index.html for the folder itself)."""
    app.mount("/ui", StaticFiles(directory=VIEWER, html=True), name="ui")
