"""Ctrl-C reaches a long call that runs without the GIL: the swarm stops at its next iteration,
the shooting at its next continuation step, and the call raises KeyboardInterrupt. Each run is
a child process that receives a real SIGINT, as a terminal's Ctrl-C sends it."""

import os
import re
import signal
import subprocess
import sys
import time

from conftest import SOURCE_DIR

# From the signal to the child's exit, on a machine that may be shared with builds: one swarm
# iteration (60 propagations of the 10 N case, 0.08 s here at load 6) and the interpreter's exit.
SWARM_PROMPT_S = 5.0
# ... or one solve of the 2 N target continuation (at most 15 Ceres iterations; its 60 solves
# took 58 s here, so the rest of the continuation would take most of a minute).
CONTINUATION_PROMPT_S = 10.0
CHILD_TIMEOUT_S = 300.0
# A signal that arrives while a progress line is printed raises in that Python call (through the
# C++ stack, also an end); this wait puts it past the line, in the swarm or the first solve,
# where the predicate sees it first.
PAST_THE_LINE_S = 0.5

SWARM = r"""
import sys
import lt3b
try:
    lt3b.approx(lt3b.Case("10N"), threads=1, progress=lambda line: print(line, flush=True))
except KeyboardInterrupt:
    print("KeyboardInterrupt", flush=True)
    sys.exit(3)
print("returned", flush=True)
"""

# The 2 N approximate solution: its direct solve fails and the continuation on the target state
# runs for a minute (shooting/README.md).
SHOOT_2N = r"""
import pathlib
import sys
import lt3b
case = lt3b.Case("2N")
path = pathlib.Path(sys.argv[1])
approx = lt3b.ApproxResult.from_json(case, path.read_text(), str(path))
try:
    lt3b.shoot(case, approx, progress=lambda line: print(line, flush=True))
except KeyboardInterrupt:
    print("KeyboardInterrupt", flush=True)
    sys.exit(3)
print("returned", flush=True)
"""


def interrupted_run(script, ready, *arguments, delay_s=0.0):
    """Runs script in a child; once a line of its output satisfies ready, waits delay_s, sends
    SIGINT, and returns the child's lines, its exit code and the seconds from the signal to its
    exit."""
    child = subprocess.Popen([sys.executable, "-c", script, *map(str, arguments)],
                             stdout=subprocess.PIPE, text=True, env=os.environ)
    lines = []
    for line in child.stdout:
        lines.append(line.rstrip("\n"))
        if ready(lines[-1]):
            break
    time.sleep(delay_s)
    sent = time.monotonic()
    child.send_signal(signal.SIGINT)
    rest, _ = child.communicate(timeout=CHILD_TIMEOUT_S)
    return lines + rest.splitlines(), child.returncode, time.monotonic() - sent


def test_ctrl_c_stops_the_swarm_at_its_next_iteration():
    lines, code, elapsed = interrupted_run(SWARM, lambda line: line.startswith("swarm   10:"),
                                           delay_s=PAST_THE_LINE_S)
    assert code == 3, lines
    assert lines[-1] == "KeyboardInterrupt"
    assert elapsed < SWARM_PROMPT_S
    # The progress prints every tenth of the 500 iterations: the swarm did not finish, and
    # nothing after it (screening, polish) ran.
    iterations = [int(m.group(1)) for m in map(re.compile(r"swarm +(\d+):").match, lines) if m]
    assert 10 <= iterations[-1] < 500
    assert not any(line.startswith(("screening", "polish")) for line in lines)


def test_ctrl_c_stops_the_target_continuation_at_its_next_step():
    lines, code, elapsed = interrupted_run(
        SHOOT_2N, lambda line: line.startswith("continuation on the target state"),
        SOURCE_DIR / "docs" / "2N" / "approx.json", delay_s=PAST_THE_LINE_S)
    assert code == 3, lines
    assert lines[-1] == "KeyboardInterrupt"
    assert elapsed < CONTINUATION_PROMPT_S
    # The continuation ended on the interrupt, and no stage ran after it (the continuation to the
    # guide's count, the altitude bound).
    ended = [line for line in lines if line.startswith("continuation to N_rev")]
    assert len(ended) == 1
    assert "the curve interrupted" in ended[0] and "by the caller" in ended[0]
    assert lines[-2] == ended[0]
