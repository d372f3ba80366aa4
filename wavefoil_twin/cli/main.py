"""`wavefoil-twin` command line: one module per subcommand, one table of exit statuses.

The exit statuses are those of ``wavefoil_twin.errors`` (0 done, 1 internal error, 2 bad input,
3 non-finite run, 4 a process of the run lost, 130 SIGINT, 143 SIGTERM; 141 when the reader of
stdout went away, as Unix tools do); SIGTERM is turned into the same ``Interrupted``
exception as Ctrl-C, so every command finishes its partial results alike for both.
"""
from __future__ import annotations

import argparse
import os
import signal
import sys

from wavefoil_twin.cli import (
    bag,
    bench,
    coefficients,
    graph,
    maneuver,
    mission,
    predict,
    rao,
    replay,
    simulate,
)
from wavefoil_twin.errors import (
    EXIT_BAD_INPUT,
    EXIT_INTERNAL,
    EXIT_NON_FINITE,
    IntegrationError,
    Interrupted,
    TwinConfigError,
    exit_status_of_interrupt,
)


def build_parser() -> argparse.ArgumentParser:
    """The whole command line; each subcommand's module adds its own parser."""
    parser = argparse.ArgumentParser(prog='wavefoil-twin', description=__doc__.split('\n')[0])
    sub = parser.add_subparsers(dest='command', required=True)
    for command in (simulate, rao, coefficients, maneuver, mission, predict, bench):
        command.add_parser(sub)

    from wavefoil_twin.sweeps import command as sweep_command
    from wavefoil_twin.sweeps import plot as sweep_plot
    p = sub.add_parser('sweep', help='run a design sweep (thesis Chapter 5) on Dask')
    sweep_command.add_sweep_arguments(p)
    p.set_defaults(func=sweep_command.sweep_command)
    p = sub.add_parser('plot', help='draw the figures of a sweep result (PNG)')
    sweep_plot.add_plot_arguments(p)
    p.set_defaults(func=sweep_plot.plot_command)

    for command in (bag, replay, graph):
        command.add_parser(sub)
    return parser


def _one_line(exc: BaseException) -> str:
    """An error's message on one line (a library's message may hold line breaks)."""
    return ' '.join(str(exc).split())


def _raise_interrupted(signum, _frame) -> None:
    raise Interrupted(signum)


def main(argv=None) -> int:
    """Run one subcommand; map its outcome onto the exit-status table (module docstring)."""
    args = build_parser().parse_args(argv)
    previous = signal.signal(signal.SIGTERM, _raise_interrupted)
    try:
        return args.func(args)
    except TwinConfigError as exc:
        print(f'wavefoil-twin: error: {_one_line(exc)}', file=sys.stderr)
        return EXIT_BAD_INPUT
    except IntegrationError as exc:
        print(f'wavefoil-twin: simulation failed: {_one_line(exc)}', file=sys.stderr)
        return EXIT_NON_FINITE
    except KeyboardInterrupt as exc:
        status = exit_status_of_interrupt(exc)
        name = 'SIGTERM' if status == 128 + signal.SIGTERM else 'SIGINT'
        print(f'wavefoil-twin: interrupted ({name})', file=sys.stderr)
        return status
    except BrokenPipeError:
        # the reader of stdout went away (`... | head`): stop quietly, as Unix tools do
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 141
    except Exception as exc:  # noqa: BLE001 - the one place that turns a bug into exit 1
        if os.environ.get('WAVEFOIL_TWIN_DEBUG'):
            raise
        print(f'wavefoil-twin: internal error (a bug in wavefoil_twin; please report it with '
              f'the command): {type(exc).__name__}: {str(exc)[:300]}', file=sys.stderr)
        return EXIT_INTERNAL
    finally:
        signal.signal(signal.SIGTERM, previous)


def console_main() -> int:
    """The ``wavefoil-twin`` console script: ``main`` in a process of its own, where the
    process layout may fork its nodes (``ros.graph.FORK_NODES``), and where every command
    reads and writes the hull tables kept between runs (``sim.model.shared_cache_dir``): a
    later ``simulate`` or ``mission`` of the same hull reads its table back (the same float64
    values) instead of computing it again (FLEUR's: ~2 s)."""
    from wavefoil_twin.ros import graph
    from wavefoil_twin.sim.model import shared_cache_dir, strip_cache_dir
    graph.FORK_NODES = True
    with strip_cache_dir(shared_cache_dir()):
        return main()


if __name__ == '__main__':
    sys.exit(console_main())
