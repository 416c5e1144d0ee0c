# Rendering releases the GIL, stops on Ctrl-C with KeyboardInterrupt and reports progress on the
# calling thread, where returning False cancels.
import os
import pathlib
import signal
import subprocess
import sys
import textwrap
import threading

import numpy as np
import pytest

import covariant
from conftest import arrays_scene

# Minutes of work at 1024 x 1024 and 4096 spp on any machine: an interrupt that were not seen
# until the end would fail the tests' timeouts.
LONG = {"spp": 4096, "resolution": (1024, 1024)}


def test_sigint_raises_keyboard_interrupt_in_a_subprocess():
    script = textwrap.dedent(f"""
        import covariant
        from conftest import arrays_scene
        scene = arrays_scene()
        print("rendering", flush=True)
        try:
            covariant.render(scene, spp={LONG["spp"]}, resolution={LONG["resolution"]})
            print("finished")
        except KeyboardInterrupt:
            print("interrupted")
    """)
    child = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, text=True,
                             cwd=pathlib.Path(__file__).parent)
    assert child.stdout.readline() == "rendering\n"
    threading.Event().wait(0.5)
    child.send_signal(signal.SIGINT)
    out, _ = child.communicate(timeout=60)
    assert out == "interrupted\n"
    assert child.returncode == 0


def test_os_kill_from_a_timer_thread_interrupts_the_render():
    timer = threading.Timer(0.3, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            covariant.render(arrays_scene(), **LONG)
    finally:
        timer.cancel()


def test_other_python_threads_run_while_rendering():
    ticks = []
    stop = threading.Event()

    def tick():
        while not stop.is_set():
            ticks.append(1)
            stop.wait(0.001)

    worker = threading.Thread(target=tick)
    worker.start()
    before = len(ticks)
    covariant.render(arrays_scene(), spp=64, resolution=(256, 192))
    during = len(ticks) - before
    stop.set()
    worker.join()
    assert during > 10


def test_progress_is_reported_on_the_calling_thread_and_reaches_one():
    seen = []
    caller = threading.get_ident()

    def progress(fraction):
        seen.append((fraction, threading.get_ident()))

    covariant.render(arrays_scene(), spp=64, resolution=(256, 192), progress=progress)
    fractions = [f for f, _ in seen]
    assert fractions == sorted(fractions) and fractions[-1] == 1.0
    assert {thread for _, thread in seen} == {caller}


def test_progress_returning_false_cancels():
    calls = []

    def progress(fraction):
        calls.append(fraction)
        return False

    with pytest.raises(covariant.Cancelled):
        covariant.render(arrays_scene(), **LONG, progress=progress)
    assert len(calls) == 1


def test_an_exception_in_progress_stops_the_render_and_propagates():
    def progress(fraction):
        raise ZeroDivisionError("from progress")

    with pytest.raises(ZeroDivisionError, match="from progress"):
        covariant.render(arrays_scene(), **LONG, progress=progress)


def test_the_scene_cannot_change_while_it_renders():
    scene = arrays_scene()
    errors = []

    def progress(fraction):
        try:
            scene.add_light({"type": "ambient"})
        except RuntimeError as error:
            errors.append(str(error))
        return False

    with pytest.raises(covariant.Cancelled):
        covariant.render(scene, **LONG, progress=progress)
    assert errors and "being rendered" in errors[0]
    assert scene.light_count == 2
    scene.add_light({"type": "ambient"})  # afterwards it can


def test_sigint_stops_bench_after_the_running_section():
    # The quick run of every section takes tens of seconds, so the signal comes while a section
    # runs: the cancel flag stops the run at the next section and that surfaces as
    # KeyboardInterrupt (not as the library's RenderCancelled, a RuntimeError).
    timer = threading.Timer(0.3, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            covariant.bench()
    finally:
        timer.cancel()
