"""Command-line conventions shared by the scripts in tools/ (argparse), the Python side of the
programs' convention (apps/common/cli.hpp, docs/decisions.md): --help lists every option with
its default, `--opt value` and `--opt=value` both work, and a mistake prints the usage and a
message naming the option, then exits with status 2 (argparse's own behaviour).

    import cli_common
    parser = cli_common.parser(__doc__)
    cli_common.add_run_dir(parser, "folder written by 03_crush_one_particle")
    cli_common.add_figure_options(parser, output=True)
    args = parser.parse_args()
"""
import argparse
import os


class _Formatter(argparse.RawDescriptionHelpFormatter, argparse.ArgumentDefaultsHelpFormatter):
    """The module docstring as written (its tables keep their layout), defaults after each help."""

    def _get_help_string(self, action):
        # No "(default: None)" after an option whose help already says what its absence means.
        if action.default is None:
            return action.help
        return super()._get_help_string(action)


def parser(doc, prog=None):
    """An ArgumentParser with the docstring as description and defaults shown in --help."""
    return argparse.ArgumentParser(prog=prog, description=doc, formatter_class=_Formatter)


def positive_int(text):
    """argparse type: an integer > 0 (a dpi, a count), with a message naming the value."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer, got '{text}'") from None
    if value <= 0:
        raise argparse.ArgumentTypeError(f"must be > 0, got {text}")
    return value


def existing_dir(text):
    """argparse type: a folder that exists (a run folder to read)."""
    if not os.path.isdir(text):
        raise argparse.ArgumentTypeError(f"no such folder: '{text}'")
    return text


def add_run_dir(p, what):
    """The positional RUN_DIR: the folder a program wrote, read by the script."""
    p.add_argument("run_dir", metavar="RUN_DIR", type=existing_dir, help=what)


def add_figure_options(p, output=False, dpi=100):
    """--dpi N for the figures written, and with output=True --output PNG for one figure."""
    p.add_argument("--dpi", type=positive_int, default=dpi, metavar="N", help="resolution of the figures (dots per inch)")
    if output:
        p.add_argument("--output", metavar="PNG", default=None,
                       help="where to write the figure (by default in RUN_DIR, see above)")


def add_program(p, what, default=None):
    """The program a script runs: --program PATH with a default, or a positional when default is None."""
    if default is None:
        p.add_argument("program", metavar="PROGRAM", help=what)
    else:
        p.add_argument("--program", metavar="PATH", default=default, help=what)


def add_group_option(p, what="run folders"):
    """--group LABEL=GLOB, repeatable and required: a labelled group of folders (see run_groups)."""
    p.add_argument("--group", action="append", required=True, metavar="LABEL=GLOB",
                   help=f"a label and a glob of {what}, split at the last '=' (a label may hold one: "
                        f"'N_b = 2=runs/trends/ball_number_2_seed*'); repeat for more groups")


def run_groups(p, specs):
    """The (label, folders) pairs of the --group specs, folders sorted; a spec without '=' or whose
    glob matches no folder is refused by p.error (usage, a message naming the spec, status 2)."""
    import glob
    groups = []
    for spec in specs:
        if "=" not in spec:
            p.error(f"--group: expected LABEL=GLOB, got '{spec}'")
        label, pattern = spec.rsplit("=", 1)  # the last "=": a label may hold one ("N_b = 2")
        folders = sorted(d for d in glob.glob(pattern) if os.path.isdir(d))
        if not folders:
            p.error(f"--group {label}: no run folder matches '{pattern}'")
        groups.append((label, folders))
    return groups
