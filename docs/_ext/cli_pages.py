"""One page per command of the ``rotordrop`` command line, written at every build from the
command line itself (its command tree, through typer), so that the reference cannot drift from
the code: a new command, option or help text appears on the next build.

The pages go to ``docs/cli/`` (generated, not committed). Each gives the command's usage line,
its help text, and a table of its arguments and options with the texts ``--help`` prints.
(typer vendors its own click, which sphinx-click does not recognise: the tree is read here
through the attributes every click command has.)
"""

from __future__ import annotations

from pathlib import Path

import typer

from rotordrop.cli import _app as codes
from rotordrop.cli import app


def _cell(text: str) -> str:
    return " ".join(text.split()).replace("|", "\\|")


def _commands(group, ctx, prefix=()):
    for name in sorted(group.list_commands(ctx)):
        cmd = group.get_command(ctx, name)
        if cmd is None or getattr(cmd, "hidden", False):
            continue
        path = (*prefix, name)
        sub = cmd.context_class(cmd, info_name=name, parent=ctx)
        yield path, cmd, sub
        if hasattr(cmd, "list_commands"):
            yield from _commands(cmd, sub, path)


def _page(path, cmd, ctx) -> str:
    prog = " ".join(("rotordrop", *path))
    lines = [f"# `{prog}`", "", "```text", ctx.get_usage().replace("Usage: ", "", 1).strip(), "```",
             ""]
    if cmd.help:
        lines += ["```text", cmd.help.strip(), "```", ""]
    args = [p for p in cmd.params if p.param_type_name == "argument" and not getattr(p, "hidden", False)]
    opts = [p for p in cmd.params if p.param_type_name == "option" and not getattr(p, "hidden", False)]
    if args:
        lines += ["## Arguments", "", "| argument | help |", "|---|---|"]
        for p in args:
            rec = p.get_help_record(ctx) or (p.name, p.help or "")
            lines.append(f"| `{_cell(rec[0])}` | {_cell(rec[1] or '')} |")
        lines.append("")
    if opts:
        lines += ["## Options", "", "| option | help |", "|---|---|"]
        for p in opts:
            rec = p.get_help_record(ctx)
            if rec:
                lines.append(f"| `{_cell(rec[0])}` | {_cell(rec[1])} |")
        lines.append("")
    if hasattr(cmd, "list_commands"):
        lines += ["## Commands", "", "```{toctree}", ":maxdepth: 1", ""]
        lines += ["-".join(sub) for sub, _, _ in _commands(cmd, ctx, path) if len(sub) == len(path) + 1]
        lines += ["```", ""]
    return "\n".join(lines)


def write_pages(app_sphinx) -> None:
    out = Path(app_sphinx.srcdir) / "cli"
    out.mkdir(exist_ok=True)
    root = typer.main.get_command(app)
    ctx = root.context_class(root, info_name="rotordrop")
    pages = {}
    top = []
    for path, cmd, sub in _commands(root, ctx):
        pages["-".join(path)] = _page(path, cmd, sub)
        if len(path) == 1:
            top.append("-".join(path))
    pages["index"] = (
        "# Command line\n\n"
        "Every command of `rotordrop`, with its arguments, options and help, generated from the "
        "command line itself at each build: `rotordrop --help` and `rotordrop COMMAND --help` "
        "print the same texts.\n\n"
        "```text\n" + root.get_help(ctx).replace("Usage: ", "", 1).strip() + "\n```\n\n"
        f"Exit codes: {codes.EXIT_OK} for any valid termination (backward whirl included), "
        f"{codes.EXIT_NUMERICAL} for a numerical failure or an internal error, "
        f"{codes.EXIT_INPUT} for invalid input (nothing computed or written), "
        f"{codes.EXIT_VERDICT} for a failed verdict under `--fail-on-verdict`, "
        f"{codes.EXIT_INTERRUPTED} on Ctrl-C.\n\n"
        "```{toctree}\n:maxdepth: 2\n\n" + "\n".join(top) + "\n```\n")
    for name, text in pages.items():
        page = out / f"{name}.md"
        if not page.exists() or page.read_text() != text:  # an unchanged page is not rebuilt
            page.write_text(text)
    for stale in out.glob("*.md"):
        if stale.stem not in pages:
            stale.unlink()


def setup(app_sphinx):
    app_sphinx.connect("builder-inited", write_pages)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
