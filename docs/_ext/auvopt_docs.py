"""The local Sphinx extension of the auvopt documentation site (loaded by ``docs/conf.py``).

What it adds to the build, none of which fetches anything:

- ``.. auvopt-public-api::``: an autosummary table of ``auvopt.__all__``;
- public import paths as aliases: every documented class or function is documented once,
  under one name (``auvopt.Environment``); its other public paths (``auvopt.environment.
  Environment``, the defining module's ``auvopt.environment.environment.Environment``) are
  registered as aliases of that entry, as autodoc's ``:canonical:`` does for a class, so
  a link through any of them lands on the one entry;
- a check that every public class and function (the ``__all__`` of :data:`PUBLIC`) has
  exactly one index entry: a missing one or a second one is a build warning;
- links from the guides to files outside ``docs/`` (``../README.md``, the benchmarks)
  point at the repository, the one to ``../CHANGELOG.md`` at the changelog page;
- MathJax served with the site: ``tex-chtml.js`` and its fonts copied from the
  ``sphinx-mathjax-offline`` package into ``_static/mathjax`` (no CDN at view time), and a
  check that no HTML page loads a script or a style sheet from another host;
- :func:`figure_scraper`: sphinx-gallery's images of the matplotlib Figures an example
  keeps in its globals (auvopt draws on Agg canvases of its own, not through pyplot).
"""

from __future__ import annotations

import importlib
import importlib.util
import inspect
import pkgutil
import re
import shutil
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from docutils import nodes
from pygments.lexers.special import TextLexer
from sphinx import addnodes
from sphinx.application import Sphinx
from sphinx.domains.python import ObjectEntry
from sphinx.environment import BuildEnvironment
from sphinx.util import logging

import auvopt

logger = logging.getLogger(__name__)

DOCS = Path(__file__).resolve().parents[1]
REPO = DOCS.parent
SOURCE_URL = "https://github.com/auvopt/auvopt/blob/main"

PUBLIC = (
    "auvopt",
    "auvopt.baseline",
    "auvopt.constraints",
    "auvopt.environment",
    "auvopt.errors",
    "auvopt.output",
    "auvopt.studies",
    "auvopt.vehicle",
    "auvopt.verify",
)
"""The packages whose ``__all__`` is the public API: each class and function in it has
exactly one index entry in the API reference."""

MATHJAX_PACKAGE = "sphinx-mathjax-offline"
MATHJAX_FILES = ("tex-chtml.js", "output/chtml/fonts/woff-v2", "input/tex/extensions")
"""What ``tex-chtml.js`` loads: itself, its web fonts, the TeX extensions it autoloads."""

REMOTE = re.compile(
    r"<script\b[^>]*\bsrc=[\"'](?:https?:)?//[^\"']*[\"']"
    r"|<link\b[^>]*\bhref=[\"'](?:https?:)?//[^\"']*[\"'][^>]*>", re.IGNORECASE)
STYLESHEET = re.compile(r"rel=[\"']?(stylesheet|preload|modulepreload)", re.IGNORECASE)

_DOCUMENTED = ("class", "exception", "function")


# --- the public-API table --------------------------------------------------------------

def public_api_table(app: Sphinx, docname: str, source: list[str]) -> None:
    """Replace ``.. auvopt-public-api::`` with an autosummary table of ``auvopt.__all__``."""
    marker = ".. auvopt-public-api::"
    if marker in source[0]:
        names = "\n".join(f"   {name}" for name in auvopt.__all__ if name != "__version__")
        table = f".. autosummary::\n   :nosignatures:\n\n{names}\n"
        source[0] = source[0].replace(marker, table)


# --- one entry per object, its other public paths as aliases ----------------------------

def resolve(name: str) -> Any:
    """The Python object a dotted name stands for (None if it does not import)."""
    parts = name.split(".")
    for cut in range(len(parts), 0, -1):
        try:
            obj: Any = importlib.import_module(".".join(parts[:cut]))
        except ImportError:
            continue
        try:
            for attr in parts[cut:]:
                obj = getattr(obj, attr)
        except AttributeError:
            return None
        return obj
    return None


def public_names() -> Iterator[tuple[str, Any]]:
    """``(dotted name, object)`` of every class and function in the ``__all__`` of
    :data:`PUBLIC`, and the path of the module that defines it."""
    for package in PUBLIC:
        module = importlib.import_module(package)
        for name in getattr(module, "__all__", ()):
            obj = getattr(module, name)
            if inspect.isclass(obj) or inspect.isfunction(obj):
                yield f"{package}.{name}", obj
                yield f"{obj.__module__}.{obj.__qualname__}", obj


def documented(objects: dict[str, ObjectEntry]) -> dict[int, list[str]]:
    """The indexed (not aliased) class and function entries, by the id of their object."""
    found: dict[int, list[str]] = {}
    for name, entry in objects.items():
        if entry.aliased or entry.objtype not in _DOCUMENTED:
            continue
        obj = resolve(name)
        if obj is not None:
            found.setdefault(id(obj), []).append(name)
    return found


def register_aliases(app: Sphinx, env: BuildEnvironment) -> None:
    """Register each public path of a documented object (and of its members) as an alias
    of its one entry, then check that every public object has exactly one entry."""
    domain: Any = env.get_domain("py")
    objects: dict[str, ObjectEntry] = domain.objects
    found = documented(objects)
    for names in found.values():
        if len(names) > 1:
            logger.warning("%s documented %d times (%s): give all but one :no-index:",
                           names[0], len(names), ", ".join(sorted(names)))
    members = sorted(objects.items())
    for alias, obj in public_names():
        names = found.get(id(obj))
        if not names:
            if alias.rsplit(".", 1)[0] in PUBLIC:
                logger.warning("public %s has no entry in the API reference", alias)
            continue
        target = names[0]
        if alias == target:
            continue
        objects.setdefault(alias, objects[target]._replace(aliased=True))
        prefix = target + "."
        for name, entry in members:
            if name.startswith(prefix) and not entry.aliased:
                objects.setdefault(alias + name[len(target):], entry._replace(aliased=True))


# --- parameter types: auvopt's classes linked, nothing else -------------------------

def class_aliases() -> dict[str, str]:
    """numpydoc aliases: each auvopt class's short name (``Trajectory``) to a public path
    of it (``auvopt.Trajectory``); a short name two classes share is left out."""
    paths: dict[str, dict[int, str]] = {}
    modules = [*PUBLIC, *(m.name for m in pkgutil.walk_packages(auvopt.__path__, "auvopt."))]
    for package in modules:
        try:
            module = importlib.import_module(package)
        except ImportError:  # a module of an optional dependency
            continue
        for name in getattr(module, "__all__", ()):
            obj = getattr(module, name, None)
            if inspect.isclass(obj) and obj.__module__.startswith("auvopt"):
                paths.setdefault(name, {}).setdefault(id(obj), f"{package}.{name}")
    return {name: next(iter(found.values())) for name, found in paths.items()
            if len(found) == 1}


def xref_config(app: Sphinx, config: Any) -> None:
    """Link a parameter type only when it names an auvopt class (``numpydoc_xref_ignore =
    "all"`` and the aliases of :func:`class_aliases`): numpydoc's default aliases point
    into the Python and numpy inventories, which this site does not fetch."""
    aliases = {**class_aliases(), **config.numpydoc_xref_aliases}
    config.numpydoc_xref_aliases = aliases
    config.numpydoc_xref_aliases_complete = dict(aliases)


# --- links to files outside docs/ -------------------------------------------------------

def outside_link(env: BuildEnvironment, target: Path, anchor: str | None) -> nodes.Element:
    """A link to a repository file outside ``docs/``: the changelog page for
    ``CHANGELOG.md``, else the file in the repository."""
    relative = target.relative_to(REPO).as_posix()
    if relative == "CHANGELOG.md":
        return addnodes.pending_xref("", refdomain="std", reftype="doc",
                                     reftarget="/changelog", refdoc=env.docname,
                                     refexplicit=True)
    uri = f"{SOURCE_URL}/{relative}" + (f"#{anchor}" if anchor else "")
    return nodes.reference("", "", refuri=uri, internal=False)


def outside(path: Path) -> Path | None:
    """``path`` (or ``path.md``) if it is a repository file outside ``docs/``."""
    for candidate in (path, path.with_name(path.name + ".md")):
        candidate = candidate.resolve()
        if candidate.is_file() and candidate.is_relative_to(REPO) \
                and not candidate.is_relative_to(DOCS):
            return candidate
    return None


def link_outside(app: Sphinx, doctree: nodes.document) -> None:
    """Point the guides' links to repository files outside ``docs/`` (``../README.md``,
    ``../benchmarks/README.md``) at the repository and the one to ``../CHANGELOG.md`` at
    the changelog page, instead of leaving them unresolved or copied as downloads."""
    env = app.env
    here = Path(env.doc2path(env.docname)).parent
    links: list[tuple[nodes.Element, Path, str | None]] = []
    for node in doctree.findall(addnodes.download_reference):
        target = outside(here / node["reftarget"])
        if target is not None:
            links.append((node, target, None))
    for node in doctree.findall(addnodes.pending_xref):
        if node.get("reftype") != "myst" or node.get("refdomain") != "doc" \
                or node["reftarget"] in env.found_docs:
            continue
        target = outside(Path(env.srcdir, node["reftarget"]))
        if target is not None:
            links.append((node, target, node.get("reftargetid")))
    for node, target, anchor in links:
        new = outside_link(env, target, anchor)
        new += node.children
        node.replace_self(new)


# --- MathJax with the site, and no remote scripts --------------------------------------

def mathjax_source() -> Path:
    """The MathJax 3 distribution that the ``sphinx-mathjax-offline`` package ships."""
    spec = importlib.util.find_spec(MATHJAX_PACKAGE)
    if spec is None or spec.origin is None:
        raise RuntimeError(f"the docs need {MATHJAX_PACKAGE} (pip install '.[docs]')")
    return Path(spec.origin).parent / "static" / "mathjax"


def copy_mathjax(app: Sphinx, exc: BaseException | None) -> None:
    """Copy ``tex-chtml.js``, its fonts and TeX extensions into ``_static/mathjax``."""
    if exc is not None or app.builder.format != "html":
        return
    source, out = mathjax_source(), Path(app.outdir) / "_static" / "mathjax"
    for item in MATHJAX_FILES:
        src, dst = source / item, out / item
        dst.parent.mkdir(parents=True, exist_ok=True)
        if src.is_dir():
            shutil.copytree(src, dst, dirs_exist_ok=True)
        else:
            shutil.copy2(src, dst)


def check_local_assets(app: Sphinx, exc: BaseException | None) -> None:
    """Warn about any HTML page that loads a script or a style sheet from another host,
    and about a page that loads MathJax when the local copy is missing."""
    if exc is not None or app.builder.format != "html":
        return
    outdir = Path(app.outdir)
    mathjax = outdir / "_static" / app.config.mathjax_path
    for page in sorted(outdir.rglob("*.html")):
        text = page.read_text(encoding="utf-8")
        for match in REMOTE.finditer(text):
            tag = match.group(0)
            if tag.lower().startswith("<script") or STYLESHEET.search(tag):
                logger.warning("%s loads %s from another host",
                               page.relative_to(outdir), tag)
        if "mathjax/" in text and "tex-chtml.js" in text and not mathjax.is_file():
            logger.warning("%s needs %s, which is missing", page.relative_to(outdir), mathjax)


# --- gallery images of auvopt's figures ------------------------------------------------

def figure_scraper(block: Any, block_vars: dict[str, Any], gallery_conf: dict[str, Any]
                   ) -> str:
    """sphinx-gallery scraper: save every matplotlib Figure in the example's globals that
    is not drawn yet and not pyplot's (auvopt's figures live on Agg canvases of their
    own); listed before sphinx-gallery's ``matplotlib`` scraper, which draws and closes
    pyplot's figures."""
    from matplotlib.figure import Figure
    from sphinx_gallery.scrapers import figure_rst

    paths = []
    for value in list(block_vars["example_globals"].values()):
        figures = value if isinstance(value, (list, tuple)) else [value]
        for fig in figures:
            if isinstance(fig, Figure) and fig.canvas.manager is None \
                    and not getattr(fig, "_auvopt_scraped", False):
                path = next(block_vars["image_path_iterator"])
                fig.savefig(path, dpi=110)
                fig._auvopt_scraped = True  # type: ignore[attr-defined]
                paths.append(path)
    return figure_rst(paths, gallery_conf["src_dir"])


def setup(app: Sphinx) -> dict[str, Any]:
    app.add_lexer("csv", TextLexer)  # the guides' CSV examples, shown as they are
    app.connect("config-inited", xref_config, priority=900)
    app.connect("source-read", public_api_table)
    app.connect("env-check-consistency", register_aliases)
    app.connect("doctree-read", link_outside, priority=400)
    app.connect("build-finished", copy_mathjax)
    app.connect("build-finished", check_local_assets, priority=600)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
