"""Sphinx configuration of the skshapelet documentation.

Build with warnings as errors (``tests/test_docs.py`` does this)::

    python -m sphinx -W -b html docs docs/_build/html

Pages are Markdown (MyST); the API reference is generated from the numpydoc
docstrings by the ``skshapelet-api`` directive defined below, which documents
every name in a module's ``__all__`` on one page, so a new public function shows
up without editing the docs.
"""

from __future__ import annotations

import importlib
import inspect
import os
import re
import sys

from docutils import nodes
from docutils.parsers.rst import directives
from docutils.statemachine import StringList
from sphinx.directives.other import TocTree
from sphinx.util import docname_join
from sphinx.util.docutils import SphinxDirective
from sphinx.util.nodes import nested_parse_with_titles

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))  # the repository, for an uninstalled tree

import skshapelet  # noqa: E402

project = "skshapelet"
author = "skshapelet developers"
copyright = "skshapelet developers, BSD-3-Clause"  # noqa: A001
release = skshapelet.__version__
version = ".".join(release.split(".")[:2])

extensions = [
    "myst_parser",
    "numpydoc",
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
]

source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
root_doc = "index"
exclude_patterns = ["_build", "**/.ipynb_checkpoints", "README.md"]

# -- MyST (Markdown pages) ----------------------------------------------------
myst_enable_extensions = ["dollarmath", "colon_fence", "deflist"]
myst_heading_anchors = 3  # [text](page.md#a-heading) links work

# -- autodoc / numpydoc --------------------------------------------------------
autodoc_typehints = "none"  # the numpydoc sections carry the types
autodoc_member_order = "bysource"
autosummary_generate = False  # the skshapelet-api directive documents members
numpydoc_show_class_members = False  # members are documented by autodoc below
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False
numpydoc_validation_checks: set = set()
numpydoc_attributes_as_param_list = True


# -- HTML ------------------------------------------------------------------------
html_theme = "pydata_sphinx_theme"
html_title = f"skshapelet {release}"
html_theme_options = {
    "navigation_with_keys": False,
    "show_toc_level": 2,
    "secondary_sidebar_items": ["page-toc"],
}
html_static_path: list = []
html_show_sourcelink = False


# -- the API directive ---------------------------------------------------------


class SkshapeletAPI(SphinxDirective):
    """Document every public name of a module: summary table, then each entry.

    ``.. skshapelet-api:: skshapelet.metrics`` imports the module and, for every
    name of its ``__all__`` (or its public names without ``__all__``), emits
    ``autoclass`` (with its own members), ``autofunction`` or ``autodata``, after
    the module docstring and an ``autosummary`` table that links to them. With
    ``:optional:`` a module that cannot be imported is skipped with a note
    instead of failing the build.
    """

    required_arguments = 1
    option_spec = {"optional": directives.flag, "exclude": directives.unchanged}

    def run(self):
        name = self.arguments[0]
        try:
            module = importlib.import_module(name)
        except ImportError as exc:
            if "optional" in self.options:
                para = nodes.paragraph(
                    text=f"{name} is not available in this build ({exc}).")
                return [para]
            raise self.error(f"cannot import {name}: {exc}") from exc
        exclude = set((self.options.get("exclude") or "").split())
        exclude.add("__version__")
        names = getattr(module, "__all__", None)
        if names is None:
            names = [n for n in vars(module) if not n.startswith("_")]
        names = [n for n in names if n not in exclude]
        lines = [f".. automodule:: {name}", "   :no-members:", "",
                 ".. currentmodule:: " + name, ""]
        if names:
            lines += [".. autosummary::", "   :nosignatures:", ""]
            lines += [f"   {n}" for n in names]
            lines.append("")
        for n in names:
            obj = getattr(module, n)
            if inspect.isclass(obj):
                lines += [f".. autoclass:: {n}", "   :members:"]
                lines += _member_options(obj)
                lines.append("")
            elif callable(obj):
                lines += [f".. autofunction:: {n}", ""]
            else:
                lines += [f".. autodata:: {n}", "   :annotation:", ""]
        node = nodes.section()
        node.document = self.state.document
        nested_parse_with_titles(self.state, StringList(lines, source=name), node)
        return node.children


def _member_options(cls):
    """autodoc options: own and skshapelet-inherited members, no sklearn ones.

    Members inherited from scikit-learn (``get_params``, ``set_output``, the
    metadata-routing ``set_*_request`` methods, ...) are documented by
    scikit-learn and their docstrings refer to its own glossary, so they are
    left out; methods a class inherits from a private skshapelet base (a
    transformer's ``fit``/``transform``) are kept.
    """
    foreign = [base.__name__ for base in cls.__mro__[1:]
               if not base.__module__.startswith("skshapelet")]
    options = []
    if foreign:
        options.append("   :inherited-members: " + ", ".join(foreign))
    routing = sorted(n for n in dir(cls) if re.fullmatch(r"set_\w+_request", n))
    if routing:
        options.append("   :exclude-members: " + ", ".join(routing))
    return options


class OptionalTocTree(TocTree):
    """A ``toctree`` that leaves out entries whose page does not exist (yet).

    Pages written by other contributors are listed with it in ``index.md``, so
    the -W build does not fail while such a page is still being written.
    """

    def run(self):
        # re-read this page in every build, so a page added later is picked up
        # by incremental builds too (see _reread_optional_toctrees)
        if not hasattr(self.env, "skshapelet_optional_toc_docs"):
            self.env.skshapelet_optional_toc_docs = set()
        self.env.skshapelet_optional_toc_docs.add(self.env.docname)
        found = self.env.found_docs
        kept = [(line, src) for line, src in zip(self.content,
                                                 self.content.items)
                if not line.strip()
                or docname_join(self.env.docname, line.strip()) in found]
        self.content = StringList([k[0] for k in kept],
                                  items=[k[1] for k in kept])
        return super().run()


#: ``name : type`` lines of numpydoc sections.
_TYPE_LINE = re.compile(r"^(\s*\*{0,2}\w+\s+:\s)(.*)$")
#: A bare word ending in "_" (``n_features_in_``), an rst reference otherwise.
_TRAILING_UNDERSCORE = re.compile(r"(?<![`\w])([A-Za-z]\w*?)_(?=[\s,.;:)\]]|$)")


def _escape_type_references(app, what, name, obj, options, lines):
    """Keep ``shape (n_features_in_,)`` in a type spec literal, not a reference.

    In reStructuredText ``word_`` is a hyperlink reference; in a docstring's
    type spec it is always an attribute name, so the underscore is escaped
    before numpydoc renders the docstring.
    """
    for i, line in enumerate(lines):
        m = _TYPE_LINE.match(line)
        if m and "`" not in m.group(2):
            lines[i] = m.group(1) + _TRAILING_UNDERSCORE.sub(r"\1\\_", m.group(2))


def _reread_optional_toctrees(app, env, added, changed, removed):
    # an environment cached before this hook existed does not know the pages:
    # re-read the root page, which holds the optional toctree
    docs = getattr(env, "skshapelet_optional_toc_docs", {app.config.root_doc})
    return sorted(docs & env.found_docs)


def _purge_optional_toctrees(app, env, docname):
    getattr(env, "skshapelet_optional_toc_docs", set()).discard(docname)


def _merge_optional_toctrees(app, env, docnames, other):
    if not hasattr(env, "skshapelet_optional_toc_docs"):
        env.skshapelet_optional_toc_docs = set()
    env.skshapelet_optional_toc_docs |= getattr(
        other, "skshapelet_optional_toc_docs", set())


def setup(app):
    app.add_directive("skshapelet-api", SkshapeletAPI)
    app.add_directive("optional-toctree", OptionalTocTree)
    app.connect("env-get-outdated", _reread_optional_toctrees)
    app.connect("env-purge-doc", _purge_optional_toctrees)
    app.connect("env-merge-info", _merge_optional_toctrees)
    # before numpydoc's own autodoc-process-docstring handler (priority 500)
    app.connect("autodoc-process-docstring", _escape_type_references, priority=400)
    return {"parallel_read_safe": True}
